//! The viewer in the browser: eframe's web runner on the page's canvas (`index.html`),
//! drawing with wgpu (WebGPU where the browser has it, else WebGL2), or, if neither
//! starts, with OpenGL (WebGL) and the CPU rasterizer for the panels. The link can name a
//! lesson or a built-in scene, or ask for the CPU rasterizer: `#lesson=4`, `#scene=teapot`,
//! `#renderer=cpu`.

use std::sync::{Arc, Mutex};

use eframe::wasm_bindgen::JsCast as _;
use eframe::web_sys;

use super::ViewerApp;
use super::args::ViewArgs;

/// What a link's fragment asks for: `#lesson=N`, `#scene=NAME`, `#exercise=N` and
/// `#renderer=cpu` (the panels drawn by the CPU rasterizer in the page, as where the
/// page's GPU does not start), joined by `&`.
#[must_use]
pub fn args_from_fragment(fragment: &str) -> ViewArgs {
    let mut args = ViewArgs::default();
    for pair in fragment.trim_start_matches('#').split('&') {
        match pair.split_once('=') {
            Some(("lesson", n)) => args.lesson = n.trim().parse().ok(),
            Some(("scene", name)) => args.example = Some(name.trim().to_string()),
            Some(("exercise", n)) => args.exercise = n.trim().parse().ok(),
            Some(("renderer", "cpu")) => args.cpu = true,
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
        // `#renderer=cpu`: WebGL draws the window, the CPU rasterizer the panels.
        let renderers = if linked.cpu {
            vec![eframe::Renderer::Glow]
        } else {
            vec![eframe::Renderer::Wgpu, eframe::Renderer::Glow]
        };
        for renderer in renderers {
            let options = eframe::WebOptions {
                renderer,
                depth_buffer: 32,
                ..Default::default()
            };
            let args = ViewArgs {
                cpu: linked.cpu || renderer == eframe::Renderer::Glow,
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
    }
}
