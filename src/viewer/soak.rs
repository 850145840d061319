//! The soak run's scripted input (`shadelab view --soak`): frame after frame, what a lesson
//! left running for an hour does to the viewer. The camera orbits every frame; every
//! [`FRAMES_PER_ACTION`] frames the next action of [`ACTIONS`] moves a slider to another
//! value, opens or closes a lesson, switches a panel's mode, cycles the fourth panel or
//! swaps the mesh. `tests/soak.sh` runs it for minutes and samples the memory.

use shading_core::glam::Vec3;
use shading_core::scene::MeshKind;
use shading_core::shading::ShadingMode;

use super::input;
use super::lessons;
use super::settings::FourthPanel;
use super::state::ViewerState;

/// Frames between two actions.
pub const FRAMES_PER_ACTION: u64 = 20;

/// What the soak does, in turn.
pub const ACTIONS: [&str; 8] = [
    "subdivisions slider",
    "shininess slider",
    "light slider",
    "crease angle slider",
    "a lesson opened or closed",
    "a panel's mode",
    "the fourth panel",
    "the mesh",
];

/// The fourth panels the soak cycles through.
const FOURTH_PANELS: [FourthPanel; 7] = [
    FourthPanel::Reference,
    FourthPanel::Error(2),
    FourthPanel::Derivative(1),
    FourthPanel::NormalError,
    FourthPanel::Scanline { rotated: false },
    FourthPanel::Difference(1, 2),
    FourthPanel::Hidden,
];

/// The meshes the soak swaps between (built-in, so the run needs no file).
const MESHES: [MeshKind; 6] = [
    MeshKind::Icosphere,
    MeshKind::UvSphere,
    MeshKind::Torus,
    MeshKind::Teapot,
    MeshKind::IrregularSphere,
    MeshKind::Cylinder,
];

/// Whether the soak takes action `action` (an index into [`ACTIONS`]): all of them, or
/// those `SHADELAB_SOAK_ACTIONS` lists (indices, comma-separated), to find which one a
/// growth of memory comes with.
fn chosen(action: usize) -> bool {
    static CHOSEN: std::sync::OnceLock<Option<Vec<usize>>> = std::sync::OnceLock::new();
    CHOSEN
        .get_or_init(|| {
            let list = std::env::var("SHADELAB_SOAK_ACTIONS").ok()?;
            Some(
                list.split(',')
                    .filter_map(|n| n.trim().parse().ok())
                    .collect(),
            )
        })
        .as_ref()
        .is_none_or(|list| list.contains(&action))
}

/// Applies frame `frame`'s input to `state`: the orbit, and on every
/// [`FRAMES_PER_ACTION`]th frame the next action. Returns that action's name.
pub fn step(state: &mut ViewerState, frame: u64) -> Option<&'static str> {
    input::edit_orbit(&mut state.settings.scene.camera, |o| {
        o.orbit(1f32.to_radians(), 0.0);
    });
    if frame == 0 || !frame.is_multiple_of(FRAMES_PER_ACTION) {
        return None;
    }
    let round = frame / FRAMES_PER_ACTION - 1;
    let action = (round % ACTIONS.len() as u64) as usize;
    if !chosen(action) {
        return None;
    }
    // Each action's value goes round its range over the run.
    let turn = (round / ACTIONS.len() as u64) as usize;
    let scene = &mut state.settings.scene;
    match action {
        0 => scene.mesh.subdivisions = [1, 3, 2, 4, 0][turn % 5],
        1 => scene.material.shininess = [5.0, 40.0, 400.0, 2000.0][turn % 4],
        2 => {
            if let Some(light) = scene.lights.first_mut() {
                let angle = (turn as f32 * 47.0).to_radians();
                light.position = Vec3::new(4.0 * angle.cos(), 2.0, 4.0 * angle.sin());
            }
        }
        3 => scene.mesh.crease_angle_deg = [180.0, 30.0, 60.0][turn % 3],
        4 => {
            if state.settings.lesson.is_some() {
                state.settings.lesson = None;
            } else if let Some(id) = lessons::by_number(1 + (turn / 2) % 10) {
                state.open_lesson(id);
            }
        }
        5 => {
            let modes = ShadingMode::RASTERIZED;
            state.settings.panels[turn % 3].mode = modes[(turn / 3) % modes.len()];
        }
        6 => state.settings.fourth_panel = FOURTH_PANELS[turn % FOURTH_PANELS.len()],
        _ => scene.mesh.kind = MESHES[turn % MESHES.len()],
    }
    Some(ACTIONS[action])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::viewer::settings::Settings;

    /// Two full rounds of every action on the document (no window): each action comes in
    /// turn, every change is one the state accepts (no error, the mesh rebuilt), and the
    /// mesh really is swapped.
    #[test]
    fn every_action_comes_in_turn_and_the_state_accepts_it() {
        let mut state = ViewerState::new(Settings::default());
        let mut seen = Vec::new();
        let mut meshes = std::collections::BTreeSet::new();
        for frame in 1..=2 * FRAMES_PER_ACTION * ACTIONS.len() as u64 {
            let before = state.settings.clone();
            if let Some(action) = step(&mut state, frame) {
                seen.push(action);
            }
            state.sync(&before);
            assert!(state.error.is_none(), "frame {frame}: {:?}", state.error);
            meshes.insert(state.settings.scene.mesh.kind.name());
        }
        assert_eq!(seen.len(), 2 * ACTIONS.len());
        assert_eq!(&seen[..ACTIONS.len()], &ACTIONS[..]);
        assert!(meshes.len() >= 2, "the mesh is swapped: {meshes:?}");
    }
}
