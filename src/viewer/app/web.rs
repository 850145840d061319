//! The running viewer in the browser: following a change of the page's link fragment, and
//! publishing what the page shows for scripts and browser tests.

use eframe::web_sys;

use super::ViewerApp;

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
        let args = crate::viewer::web::args_from_fragment(fragment);
        if let Some((file, text)) = args
            .example
            .as_deref()
            .and_then(crate::viewer::examples::example)
        {
            self.state.open_scene_text(&file, text);
        }
        if let Some(id) = args.lesson.and_then(crate::viewer::lessons::by_number) {
            self.state.open_lesson(id);
        }
    }
}

/// What the page shows, as JSON in the hidden element `#shadelab_state`, for scripts and
/// browser tests (the canvas itself has no text to read): frames drawn, the last finished
/// frame's own pass in milliseconds (`ui_ms`: the page's work for that frame, the CPU
/// panels included, without the browser's compositing and waiting), the renderer, the
/// open lesson, the error and status lines, the mesh kind and its triangle count, the
/// wireframe overlay, the explained pixel, and each panel's title and rectangle in CSS
/// pixels. The native viewer prints the same panel lines with `--screenshot`.
impl ViewerApp {
    pub(super) fn publish_state(&self, renderer_line: &str) {
        let app = self;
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
            "ui_ms": app.stats.ui_ms,
            "renderer": renderer_line,
            "lesson": settings.lesson.map(|id| crate::viewer::lessons::lesson(id).heading()),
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
}
