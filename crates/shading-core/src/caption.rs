//! The words under a panel: its title and subtitle, the same in the viewer, in its exports
//! and in `shadelab compare`, built from what the panel's options really are.

use crate::illumination::IlluminationModel;
use crate::shading::{Interpolation, ShadingOptions};

/// A panel's title ("Gouraud") and subtitle ("per vertex, Phong lighting, affine").
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PanelCaption {
    /// The mode's name, e.g. "Gouraud".
    pub title: String,
    /// How it is shaded: the frequency, then the lighting, the interpolation and renormalization
    /// where they apply.
    pub subtitle: String,
}

/// The caption of a panel shaded with `options` under `model`. `mark_perspective` names
/// perspective-correct interpolation too, for comparisons where another panel is affine
/// (otherwise only the exception, affine, is named).
#[must_use]
pub fn panel_caption(
    options: &ShadingOptions,
    model: IlluminationModel,
    mark_perspective: bool,
) -> PanelCaption {
    let mode = options.mode;
    let mut subtitle = mode.frequency().to_string();
    if mode != crate::shading::ShadingMode::Reference {
        subtitle.push_str(&format!(", {} lighting", model.label()));
    }
    if mode.is_smooth() {
        match options.interpolation {
            Interpolation::Affine => subtitle.push_str(", affine"),
            Interpolation::Perspective if mark_perspective => {
                subtitle.push_str(", perspective-correct");
            }
            Interpolation::Perspective => {}
        }
    }
    if mode == crate::shading::ShadingMode::Phong && !options.renormalize {
        subtitle.push_str(", not renormalized");
    }
    PanelCaption {
        title: mode.label().to_string(),
        subtitle,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::ShadingMode;

    fn caption(mode: ShadingMode, interpolation: Interpolation, renormalize: bool) -> String {
        let options = ShadingOptions {
            mode,
            interpolation,
            renormalize,
            ..ShadingOptions::default()
        };
        panel_caption(&options, IlluminationModel::BlinnPhong, false).subtitle
    }

    #[test]
    fn subtitles_name_the_frequency_the_model_and_every_exception() {
        use Interpolation::{Affine, Perspective};
        assert_eq!(
            caption(ShadingMode::Flat, Affine, true),
            "per polygon, Blinn-Phong lighting",
            "flat shading interpolates nothing, so affine is not mentioned"
        );
        assert_eq!(
            caption(ShadingMode::Gouraud, Affine, false),
            "per vertex, Blinn-Phong lighting, affine",
            "renormalization is Phong's"
        );
        assert_eq!(
            caption(ShadingMode::Phong, Perspective, false),
            "per pixel, Blinn-Phong lighting, not renormalized"
        );
        assert_eq!(
            caption(ShadingMode::Reference, Affine, true),
            "exact surface, ray-cast"
        );
        let marked = panel_caption(&ShadingOptions::default(), IlluminationModel::Phong, true);
        assert_eq!(marked.title, "Phong");
        assert_eq!(
            marked.subtitle,
            "per pixel, Phong lighting, perspective-correct"
        );
    }
}
