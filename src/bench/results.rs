//! What the sweep measured and what is fitted to it: one [`Row`] per configuration, the
//! meshes and levels of the sweep, the convergence orders and the Pareto front of error
//! against time.

use shading_core::scene::MeshKind;
use shading_core::shading::ShadingMode;

/// One measured configuration.
#[derive(Clone, Debug)]
pub struct Row {
    pub mesh: &'static str,
    pub mode: ShadingMode,
    pub renderer: &'static str,
    pub level: u32,
    pub triangles: usize,
    /// Mean edge length of the triangles (world units), for the convergence fit.
    pub edge: f64,
    pub width: u32,
    pub height: u32,
    pub time_ms: f64,
    pub rmse: f64,
    pub max_err: u8,
    pub flip_mean: f32,
    pub silhouette_px: usize,
    /// Interior RMSE in linear light before 8-bit quantization, far from the silhouette
    /// (see [`shading_core::metrics::far_from_silhouette`]); only for the CPU rasterizer, whose float framebuffer
    /// this needs (the GPU path reads back 8-bit sRGB).
    pub rmse_linear: Option<f64>,
    /// GPU rows: the median GPU time of the render pass alone (timestamp queries), where
    /// the adapter has them. `time_ms` is wall time including the read-back for every row.
    pub gpu_pass_ms: Option<f64>,
}

impl Row {
    /// The row's values in the order of the CSV header.
    pub(super) fn fields(&self) -> [String; 14] {
        [
            self.mesh.to_string(),
            self.mode.label().to_lowercase(),
            self.renderer.to_string(),
            self.level.to_string(),
            self.triangles.to_string(),
            self.width.to_string(),
            self.height.to_string(),
            format!("{:.3}", self.time_ms),
            format!("{:.3}", self.rmse),
            self.max_err.to_string(),
            format!("{:.4}", self.flip_mean),
            self.silhouette_px.to_string(),
            self.rmse_linear
                .map_or(String::new(), |e| format!("{e:.4}")),
            self.gpu_pass_ms
                .map_or(String::new(), |t| format!("{t:.3}")),
        ]
    }
}

/// The meshes of the sweep.
pub const MESHES: [(&str, MeshKind); 3] = [
    ("icosphere", MeshKind::Icosphere),
    ("uv-sphere", MeshKind::UvSphere),
    ("torus", MeshKind::Torus),
];
/// Tessellation levels per mesh.
pub const LEVELS: u32 = 5;

/// Which error a convergence order is fitted to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorMeasure {
    /// 8-bit sRGB interior RMSE (both renderers).
    Encoded,
    /// Linear-light RMSE far from the silhouette (CPU rows only).
    Linear,
}

impl ErrorMeasure {
    fn of(self, row: &Row) -> Option<f64> {
        match self {
            Self::Encoded => Some(row.rmse),
            Self::Linear => row.rmse_linear,
        }
    }
}

/// Least-squares slope of log(error) against log(edge length) for one mode's rows at
/// 256x256 and tessellation `levels`: the convergence order (1 for flat, 2 for Gouraud and
/// Phong, in theory, once the triangles are small next to the highlight).
#[must_use]
pub fn convergence_order(
    rows: &[Row],
    mesh: &str,
    mode: ShadingMode,
    renderer: &str,
    measure: ErrorMeasure,
    levels: std::ops::RangeInclusive<u32>,
) -> Option<f64> {
    let points: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.mesh == mesh && r.mode == mode && r.renderer == renderer && r.width == 256)
        .filter(|r| levels.contains(&r.level))
        .filter_map(|r| {
            measure
                .of(r)
                .filter(|e| *e > 0.0)
                .map(|e| (r.edge.ln(), e.ln()))
        })
        .collect();
    if points.len() < 3 {
        return None;
    }
    let n = points.len() as f64;
    let (mx, my) = (
        points.iter().map(|p| p.0).sum::<f64>() / n,
        points.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let num: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    Some(num / den)
}

/// Indices of the rows on the Pareto front of (time, error): no other row is both faster
/// and more accurate. Sorted by time.
#[must_use]
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|a, b| {
        points[*a]
            .0
            .total_cmp(&points[*b].0)
            .then(points[*a].1.total_cmp(&points[*b].1))
    });
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for i in order {
        if points[i].1 < best {
            best = points[i].1;
            front.push(i);
        }
    }
    front
}

/// The fitted orders, one line per mesh, renderer, measure and range of levels: all
/// levels, and the three finest (nearer the asymptotic order; the coarse levels miss or
/// smear the highlight, which Gouraud's error is mostly about).
#[must_use]
pub fn order_lines(rows: &[Row]) -> Vec<(String, [Option<f64>; 3])> {
    let mut out = Vec::new();
    for (mesh, _) in MESHES {
        for (renderer, measure, label, levels, range) in [
            (
                "cpu",
                ErrorMeasure::Linear,
                "cpu, linear light",
                0..=LEVELS - 1,
                "all levels",
            ),
            (
                "cpu",
                ErrorMeasure::Linear,
                "cpu, linear light",
                LEVELS - 3..=LEVELS - 1,
                "finest 3",
            ),
            (
                "cpu",
                ErrorMeasure::Encoded,
                "cpu, 8-bit",
                0..=LEVELS - 1,
                "all levels",
            ),
            (
                "gpu",
                ErrorMeasure::Encoded,
                "gpu, 8-bit",
                0..=LEVELS - 1,
                "all levels",
            ),
        ] {
            let orders = ShadingMode::RASTERIZED
                .map(|mode| convergence_order(rows, mesh, mode, renderer, measure, levels.clone()));
            if orders.iter().any(Option::is_some) {
                out.push((format!("{mesh} {label}, {range}"), orders));
            }
        }
    }
    out
}
