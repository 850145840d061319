//! The meshes the panels draw: the scene's, and, for a panel whose normals differ from the
//! scene's (lesson 8's four weightings side by side), the same mesh with that panel's
//! normals: built on first use from the one loaded mesh and kept until it changes.

use std::sync::{Arc, Mutex, PoisonError};

use shading_core::normals::NormalWeighting;
use shading_core::render::{PreparedMesh, build_render_mesh_for};
use shading_core::scene::{MeshSpec, Scene};

/// The scene's prepared mesh and its per-weighting variants.
pub struct PanelMeshes {
    base: Arc<PreparedMesh>,
    generation: u64,
    /// The `[mesh]` the base was built from.
    spec: MeshSpec,
    variants: Mutex<Vec<(NormalWeighting, Arc<PreparedMesh>)>>,
}

impl PanelMeshes {
    #[must_use]
    pub fn new(base: Arc<PreparedMesh>, generation: u64, spec: MeshSpec) -> Self {
        Self {
            base,
            generation,
            spec,
            variants: Mutex::default(),
        }
    }

    /// The scene's own mesh.
    #[must_use]
    pub fn base(&self) -> &Arc<PreparedMesh> {
        &self.base
    }

    #[must_use]
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The mesh `scene` asks for (the base unless its normals differ) and its generation:
    /// the base's for the base, one of its own for each variant (the high bit set, so that
    /// it never equals a base generation), for the caches and GPU uploads that compare it.
    #[must_use]
    pub fn for_scene(&self, scene: &Scene) -> (Arc<PreparedMesh>, u64) {
        let weighting = scene.mesh.weighting();
        if weighting == self.spec.weighting() {
            return (self.base.clone(), self.generation);
        }
        let index = NormalWeighting::ALL
            .iter()
            .position(|w| *w == weighting)
            .unwrap_or(0) as u64;
        let generation = (1 << 63) | (self.generation << 3) | index;
        let mut variants = self.variants.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some((_, prepared)) = variants.iter().find(|(w, _)| *w == weighting) {
            return (prepared.clone(), generation);
        }
        let spec = MeshSpec {
            normals: Some(weighting),
            ..self.spec.clone()
        };
        let (render_mesh, warnings) = build_render_mesh_for(&self.base.mesh, &spec);
        let prepared = Arc::new(PreparedMesh {
            mesh: self.base.mesh.clone(),
            render_mesh,
            warnings,
            patch_reference: self.base.patch_reference.clone(),
        });
        variants.push((weighting, prepared.clone()));
        (prepared, generation)
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    #[test]
    fn a_panel_with_other_normals_gets_its_own_mesh_once() {
        let mut scene = Scene::from_toml_str("", Path::new("t.toml")).unwrap();
        scene.mesh.kind = shading_core::scene::MeshKind::IrregularSphere;
        let base = Arc::new(PreparedMesh::new(&scene).unwrap());
        let meshes = PanelMeshes::new(base.clone(), 7, scene.mesh.clone());
        let (same, generation) = meshes.for_scene(&scene);
        assert!(Arc::ptr_eq(&same, &base));
        assert_eq!(generation, 7);

        let mut max = scene.clone();
        max.mesh.normals = Some(NormalWeighting::Max);
        let (variant, variant_generation) = meshes.for_scene(&max);
        assert_ne!(variant_generation, 7);
        assert_ne!(variant.render_mesh.normals, base.render_mesh.normals);
        assert_eq!(
            variant.render_mesh.positions.len(),
            base.render_mesh.positions.len()
        );
        let (again, again_generation) = meshes.for_scene(&max);
        assert!(Arc::ptr_eq(&again, &variant), "built once");
        assert_eq!(again_generation, variant_generation);
        let mut mean = scene;
        mean.mesh.normals = Some(NormalWeighting::Mean);
        assert_ne!(meshes.for_scene(&mean).1, variant_generation);
    }
}
