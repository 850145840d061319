//! The viewer in the browser: eframe's web runner on the page's canvas (`index.html`),
//! drawing with wgpu (WebGPU where the browser has it, else WebGL2), or, if neither
//! starts, with OpenGL (WebGL) and the CPU rasterizer for the panels. The link can name a
//! lesson or a built-in scene: `#lesson=4`, `#scene=teapot`.

use std::sync::{Arc, Mutex};

use eframe::wasm_bindgen::JsCast as _;
use eframe::web_sys;

use super::{ViewArgs, ViewerApp};

/// What a link's fragment asks for: `#lesson=N` and/or `#scene=NAME` (joined by `&`).
#[must_use]
pub fn args_from_fragment(fragment: &str) -> ViewArgs {
    let mut args = ViewArgs::default();
    for pair in fragment.trim_start_matches('#').split('&') {
        match pair.split_once('=') {
            Some(("lesson", n)) => args.lesson = n.trim().parse().ok(),
            Some(("scene", name)) => args.example = Some(name.trim().to_string()),
            Some(("exercise", n)) => args.exercise = n.trim().parse().ok(),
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
        for renderer in [eframe::Renderer::Wgpu, eframe::Renderer::Glow] {
            let options = eframe::WebOptions {
                renderer,
                depth_buffer: 32,
                ..Default::default()
            };
            let args = ViewArgs {
                cpu: renderer == eframe::Renderer::Glow,
                ..args_from_fragment(&fragment)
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

impl ViewerApp {
    /// Follows a change of the page's link fragment (a teacher's page linking `#lesson=2`
    /// while the viewer is open): opens that lesson or scene. The fragment the page was
    /// opened with was followed at start.
    pub(super) fn follow_link(&mut self, fragment: &str) {
        let Some(last) = self.link.replace(fragment.to_string()) else {
            return;
        };
        if last == fragment {
            return;
        }
        let args = args_from_fragment(fragment);
        if let Some((file, text)) = args.example.as_deref().and_then(super::examples::example) {
            self.state.open_scene_text(&file, text);
        }
        if let Some(id) = args.lesson.and_then(super::lessons::by_number) {
            self.state.open_lesson(id);
        }
    }
}

/// What the page shows, as JSON in the hidden element `#shadelab_state`, for scripts and
/// browser tests (the canvas itself has no text to read): frames drawn, the renderer, the
/// open lesson, the error and status lines, the mesh kind and its triangle count, the
/// wireframe overlay, the explained pixel, and each panel's title and rectangle in CSS
/// pixels. The
/// native viewer prints the same panel lines with `--screenshot`.
pub fn publish_state(app: &ViewerApp, renderer_line: &str) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let element = match document.get_element_by_id("shadelab_state") {
        Some(element) => element,
        None => {
            let Ok(element) = document.create_element("div") else {
                return;
            };
            element.set_id("shadelab_state");
            let _ = element.set_attribute("hidden", "");
            if let Some(body) = document.body() {
                let _ = body.append_child(&element);
            }
            element
        }
    };
    let settings = &app.state.settings;
    let panels: Vec<serde_json::Value> = app
        .layouts
        .iter()
        .map(|l| {
            let r = l.viewport;
            serde_json::json!({
                "title": l.caption.title,
                "subtitle": l.caption.subtitle,
                "x": r.left(), "y": r.top(), "w": r.width(), "h": r.height(),
            })
        })
        .collect();
    let state = serde_json::json!({
        "frames": app.stats.count,
        "renderer": renderer_line,
        "lesson": settings.lesson.map(|id| super::lessons::lesson(id).heading()),
        "error": app.state.error,
        "status": app.state.status,
        "mesh": settings.scene.mesh.kind.name(),
        "triangles": app.state.render_mesh().triangle_count(),
        "wireframe": settings.overlays.wireframe,
        "explained": app.windows.explain.shown().map(|e| e.pixel),
        "panels": panels,
        "lab": {
            "open": settings.shader_lab.open,
            "exercise": settings.shader_lab.exercise,
            "program": app.state.lab_program.as_ref().map(|p| p.generation),
            "fragment_lines": settings.shader_lab.sources.fragment.lines().count(),
        },
    });
    element.set_text_content(Some(&state.to_string()));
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
    }
}
