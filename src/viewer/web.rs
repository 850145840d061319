//! The viewer in the browser: eframe's web runner on the page's canvas (`index.html`),
//! drawing with wgpu (WebGPU where the browser has it, else WebGL2), or, if neither
//! starts, with OpenGL (WebGL) and the CPU rasterizer for the panels. Where the page's
//! WebGL is a software rasterizer (SwiftShader, ...), WebGL and the CPU rasterizer first:
//! they draw the frame in half the time (`software_webgl`). The link can name a lesson or a
//! built-in scene, or choose the renderer: `#lesson=4`, `#scene=teapot`, `#renderer=cpu`,
//! `#renderer=gpu`.

use std::sync::{Arc, Mutex};

use eframe::wasm_bindgen::JsCast as _;
use eframe::web_sys;

use super::ViewerApp;
use super::args::ViewArgs;
use super::software_webgl::software_renderer;

/// What a link's fragment asks for: `#lesson=N`, `#scene=NAME`, `#exercise=N`,
/// `#renderer=cpu` (the panels drawn by the CPU rasterizer in the page, as where the
/// page's GPU does not start) and `#renderer=gpu` (the panels on the page's GPU, a
/// software one too), joined by `&`.
#[must_use]
pub fn args_from_fragment(fragment: &str) -> ViewArgs {
    let mut args = ViewArgs::default();
    for pair in fragment.trim_start_matches('#').split('&') {
        match pair.split_once('=') {
            Some(("lesson", n)) => args.lesson = n.trim().parse().ok(),
            Some(("scene", name)) => args.example = Some(name.trim().to_string()),
            Some(("exercise", n)) => args.exercise = n.trim().parse().ok(),
            Some(("renderer", "cpu")) => args.cpu = true,
            Some(("renderer", "gpu")) => args.gpu_panels = true,
            _ => {}
        }
    }
    args
}

/// Starts the viewer on the canvas `shadelab_canvas`; the page's `loading` element is
/// removed once it runs, or says why it could not start.
pub fn start() {
    wasm_bindgen_futures::spawn_local(async {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            return;
        };
        let fragment = web_sys::window()
            .and_then(|w| w.location().hash().ok())
            .unwrap_or_default();
        let Some(canvas) = document
            .get_element_by_id("shadelab_canvas")
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            return;
        };
        let mut result = Err(eframe::wasm_bindgen::JsValue::NULL);
        let mut reasons = Vec::new();
        let linked = args_from_fragment(&fragment);
        // A software WebGL: WebGL for the window and the CPU rasterizer for the panels
        // (wgpu's window only if WebGL does not start), unless the link asks for the GPU
        // or opens the Shader lab, whose GLSL only a GPU runs.
        let software = if linked.cpu || linked.gpu_panels || linked.exercise.is_some() {
            None
        } else {
            page_webgl_renderer().and_then(|name| software_renderer(&name))
        };
        // `#renderer=cpu`: WebGL draws the window, the CPU rasterizer the panels.
        let renderers = if linked.cpu {
            vec![eframe::Renderer::Glow]
        } else if software.is_some() {
            vec![eframe::Renderer::Glow, eframe::Renderer::Wgpu]
        } else {
            vec![eframe::Renderer::Wgpu, eframe::Renderer::Glow]
        };
        for renderer in renderers {
            let options = eframe::WebOptions {
                renderer,
                depth_buffer: 32,
                ..Default::default()
            };
            let on_glow = renderer == eframe::Renderer::Glow;
            let args = ViewArgs {
                cpu: linked.cpu || on_glow,
                software_gpu: software.filter(|_| on_glow).map(String::from),
                ..linked.clone()
            };
            result = eframe::WebRunner::new()
                .start(
                    canvas.clone(),
                    options,
                    Box::new(move |cc| {
                        Ok(Box::new(ViewerApp::new(
                            cc,
                            args,
                            Arc::new(Mutex::new(None)),
                        )))
                    }),
                )
                .await;
            match &result {
                Ok(()) => break,
                Err(e) => reasons.push(format!("{renderer:?}: {e:?}")),
            }
        }
        if let Some(loading) = document.get_element_by_id("loading") {
            match result {
                Ok(()) => loading.remove(),
                Err(_) => loading.set_inner_html(&format!(
                    "<p>shadelab could not start: this browser offers neither WebGPU nor WebGL2 \
                     (or they are turned off). Try a current Firefox, Chrome or Safari.</p>\
                     <p><small>{}</small></p>",
                    reasons.join("; ")
                )),
            }
        }
    });
}

/// The name of the renderer behind the page's WebGL2, from a context of its own: the
/// unmasked name where the browser gives it (`WEBGL_debug_renderer_info`), else the
/// `RENDERER` string. `None` without WebGL2. The context is given back at once
/// (`WEBGL_lose_context`): a page may hold only a few, and the viewer makes its own.
fn page_webgl_renderer() -> Option<String> {
    use eframe::web_sys::WebGl2RenderingContext as Gl;
    /// `WEBGL_debug_renderer_info`'s `UNMASKED_RENDERER_WEBGL`.
    const UNMASKED_RENDERER_WEBGL: u32 = 0x9246;
    let document = web_sys::window()?.document()?;
    let canvas: web_sys::HtmlCanvasElement =
        document.create_element("canvas").ok()?.dyn_into().ok()?;
    let gl: Gl = canvas.get_context("webgl2").ok()??.dyn_into().ok()?;
    let parameter = match gl.get_extension("WEBGL_debug_renderer_info") {
        Ok(Some(_)) => UNMASKED_RENDERER_WEBGL,
        _ => Gl::RENDERER,
    };
    let name = gl.get_parameter(parameter).ok()?.as_string();
    lose_context(&gl);
    name
}

/// Frees `gl`'s context now rather than when the garbage collector finds it.
fn lose_context(gl: &web_sys::WebGl2RenderingContext) {
    use web_sys::js_sys::{Function, Reflect};
    let Ok(Some(extension)) = gl.get_extension("WEBGL_lose_context") else {
        return;
    };
    if let Ok(lose) = Reflect::get(&extension, &"loseContext".into())
        && let Ok(lose) = lose.dyn_into::<Function>()
    {
        let _ = lose.call0(&extension);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fragment_names_a_lesson_or_a_scene() {
        assert_eq!(args_from_fragment("#lesson=4").lesson, Some(4));
        let both = args_from_fragment("#scene=teapot&lesson=2");
        assert_eq!(
            (both.lesson, both.example.as_deref()),
            (Some(2), Some("teapot"))
        );
        assert_eq!(args_from_fragment("").lesson, None);
        assert_eq!(args_from_fragment("#lesson=x").lesson, None);
        assert_eq!(args_from_fragment("#exercise=3").exercise, Some(3));
        assert!(args_from_fragment("#lesson=1&renderer=cpu").cpu);
        assert!(!args_from_fragment("#renderer=gpu").cpu);
        assert!(args_from_fragment("#renderer=gpu").gpu_panels);
    }
}
