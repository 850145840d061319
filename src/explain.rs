//! `shadelab explain SCENE --pixel X Y [--json]`: shading-core's explanation of one pixel
//! in each mode, as the lecture's equation with the numbers filled in (text), or as one
//! JSON object in the documented format (`--json`).

use std::path::Path;

use serde_json::{Value, json};
use shading_core::explain::{Evaluation, ModeExplanation, PixelExplanation};
use shading_core::glam::Vec3;
use shading_core::scene::Scene;
use shading_core::shading::ShadingMode;

fn v3(v: Vec3) -> Value {
    json!([v.x, v.y, v.z])
}

fn evaluation_json(e: Option<&Evaluation>) -> (Value, Value) {
    let Some(e) = e else {
        let zero = v3(Vec3::ZERO);
        let terms = json!({"emissive": zero, "ambient": zero, "diffuse": zero, "specular": zero});
        return (terms, json!([]));
    };
    let terms = json!({
        "emissive": v3(e.terms.emissive),
        "ambient": v3(e.terms.ambient),
        "diffuse": v3(e.terms.diffuse),
        "specular": v3(e.terms.specular),
    });
    let lights = e
        .lights
        .iter()
        .map(|l| {
            json!({
                "l": v3(l.l),
                "n_dot_l": l.n_dot_l,
                "spec_cos": l.spec_cos,
                "diffuse": v3(l.diffuse),
                "specular": v3(l.specular),
            })
        })
        .collect();
    (terms, Value::Array(lights))
}

fn mode_json(m: &ModeExplanation) -> Value {
    let (terms, lights) = evaluation_json(m.evaluation.as_ref());
    let mut object = json!({
        "covered": m.covered,
        "rgb8": m.rgb8,
        "linear": v3(m.linear),
        "terms": terms,
        "lights": lights,
        "triangle": m.triangle,
        "polygon": m.polygon,
    });
    if let Some(e) = &m.evaluation {
        object["point_in_world"] = v3(e.point_in_world);
        object["n_in_world"] = v3(e.n_in_world);
        object["v"] = v3(e.v);
    }
    if m.mode == ShadingMode::Gouraud {
        object["vertices"] = m
            .vertices
            .iter()
            .map(|v| json!({"index": v.index, "linear": v3(v.linear), "weight": v.weight}))
            .collect();
    }
    object
}

/// The binding format: `{"pixel": [x, y], "modes": {"flat": M, "gouraud": M, "phong": M}}`
/// (plus `"size"`, and per mode `"triangle"`, `"polygon"`, `"point_in_world"`,
/// `"n_in_world"` and `"v"`).
#[must_use]
pub fn to_json(explained: &PixelExplanation) -> Value {
    let mut modes = serde_json::Map::new();
    for m in &explained.modes {
        modes.insert(m.mode.label().to_lowercase(), mode_json(m));
    }
    json!({"pixel": explained.pixel, "size": explained.size, "modes": modes})
}

fn fmt3(v: Vec3) -> String {
    format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z)
}

fn evaluation_text(out: &mut String, e: &Evaluation, scene: &Scene) {
    let h = scene.material.shininess;
    let spec_name = match scene.lighting.model {
        shading_core::illumination::IlluminationModel::Phong => "v.r",
        shading_core::illumination::IlluminationModel::BlinnPhong => "n.h",
    };
    out.push_str(&format!(
        "  p  {}\n  n  {}\n  v  {}\n",
        fmt3(e.point_in_world),
        fmt3(e.n_in_world),
        fmt3(e.v)
    ));
    for (j, l) in e.lights.iter().enumerate() {
        out.push_str(&format!(
            "  light {}: l {}\n    n.l {:.4}   {spec_name} {:.4}\n    k_D I_D max(n.l, 0)  {}\n    k_S I_S ({spec_name})^{h}  {}\n",
            j + 1,
            fmt3(l.l),
            l.n_dot_l,
            l.spec_cos,
            fmt3(l.diffuse),
            fmt3(l.specular),
        ));
    }
    let t = &e.terms;
    out.push_str(&format!(
        "  I_E         {}\n  + k_A I_A   {}\n  + diffuse   {}\n  + specular  {}\n  = I         {}\n",
        fmt3(t.emissive),
        fmt3(t.ambient),
        fmt3(t.diffuse),
        fmt3(t.specular),
        fmt3(t.total())
    ));
}

/// The explanation as text: the equation with its numbers, per mode.
#[must_use]
pub fn to_text(explained: &PixelExplanation, scene: &Scene, path: &Path) -> String {
    let [x, y] = explained.pixel;
    let [w, h] = explained.size;
    let mut out = format!(
        "pixel ({x}, {y}) of {}'s {w}x{h} image; {} model, {:?} interpolation\n",
        path.display(),
        scene.lighting.model.label(),
        scene.shading.interpolation
    );
    out.push_str(EQUATION);
    out.push('\n');
    for m in &explained.modes {
        out.push('\n');
        out.push_str(&mode_text(m, explained, scene));
    }
    out
}

/// The lecture's equation.
pub const EQUATION: &str = "I = I_E + k_A I_A + sum over lights [k_D I_D (n.l) + k_S I_S (v.r)^h]";

/// One mode's explanation as text (the viewer shows the three side by side).
#[must_use]
pub fn mode_text(m: &ModeExplanation, explained: &PixelExplanation, scene: &Scene) -> String {
    let mut out = String::new();
    let label = m.mode.label();
    if !m.covered {
        return format!("{label}: not covered (background {:?})\n", m.rgb8);
    }
    let (triangle, polygon) = (m.triangle.unwrap_or(0), m.polygon.unwrap_or(0));
    match m.mode {
        ShadingMode::Flat => out.push_str(&format!(
            "{label}: polygon {polygon} (triangle {triangle})\n  lit once, at its centroid with its face\n  normal; every pixel of it gets this colour\n"
        )),
        ShadingMode::Gouraud => {
            out.push_str(&format!(
                "{label}: triangle {triangle}\n  each vertex is lit and clamped, then the\n  colours are interpolated\n"
            ));
            for v in &m.vertices {
                out.push_str(&format!(
                    "  vertex {}: weight {:.4}\n    colour {}\n    its specular {:.4}\n",
                    v.index,
                    v.weight,
                    fmt3(v.linear),
                    v.evaluation.terms.specular.max_element()
                ));
            }
            out.push_str(&format!("  sum of weight x colour\n  = I  {}\n", fmt3(m.linear)));
            let vertex_specular = m
                .vertices
                .iter()
                .map(|v| v.evaluation.terms.specular.max_element())
                .fold(0.0f32, f32::max);
            let phong = explained
                .modes
                .iter()
                .find(|m| m.mode == ShadingMode::Phong)
                .and_then(|m| m.evaluation.as_ref())
                .map(|e| e.terms.specular.max_element());
            if let Some(phong) = phong
                && phong > 0.05
                && vertex_specular < 0.5 * phong
            {
                out.push_str(&format!(
                    "  The highlight Phong finds here (specular\n  {phong:.4}) is at no vertex (largest vertex\n  specular {vertex_specular:.4}): interpolating the\n  vertex colours cannot bring it back.\n"
                ));
            }
        }
        _ => out.push_str(&format!(
            "{label}: triangle {triangle}\n  position and normal interpolated, the\n  normal {}, lit at the pixel\n",
            if scene.shading.renormalize {
                "renormalized"
            } else {
                "not renormalized"
            }
        )),
    }
    if m.mode != ShadingMode::Gouraud
        && let Some(e) = &m.evaluation
    {
        evaluation_text(&mut out, e, scene);
    }
    out.push_str(&format!(
        "  clamped to [0, 1], encoded ({}):\n  rgb8 {:?}\n",
        match scene.lighting.gamma {
            shading_core::color::Gamma::Srgb => "sRGB",
            shading_core::color::Gamma::None => "no gamma",
        },
        m.rgb8
    ));
    out
}
