//! Frame timing: the status line's last frame and UI times, and for `--frame-stats` every
//! frame's, summarized as a median and a 90th percentile after a warm-up.

use web_time::Instant;

/// Frame timing for the status line, and for `--frame-stats`.
#[derive(Default)]
pub struct FrameStats {
    pub count: u64,
    pub last_frame: Option<Instant>,
    pub frame_ms: f32,
    pub ui_ms: f32,
    /// Every frame-to-frame time (ms) and UI time, when statistics were asked for.
    pub samples: Option<Vec<(f32, f32)>>,
}

impl FrameStats {
    /// "frame time: median 41.2 ms, p90 45.0 ms (ui median 1.1 ms) over 90 frames" over
    /// the samples after the first tenth (warm-up: the first frames lay out and upload).
    #[must_use]
    pub fn summary(&self) -> Option<String> {
        let samples = self.samples.as_ref()?;
        let steady = &samples[samples.len() / 10..];
        let quantile = |mut v: Vec<f32>, q: f32| {
            v.sort_by(f32::total_cmp);
            v.get(((v.len() as f32 - 1.0) * q).round() as usize)
                .copied()
        };
        let frames: Vec<f32> = steady.iter().map(|s| s.0).collect();
        let ui: Vec<f32> = steady.iter().map(|s| s.1).collect();
        Some(format!(
            "frame time: median {:.1} ms, p90 {:.1} ms (ui median {:.1} ms) over {} frames",
            quantile(frames.clone(), 0.5)?,
            quantile(frames, 0.9)?,
            quantile(ui, 0.5)?,
            steady.len()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_skips_the_warm_up_and_reads_the_quantiles() {
        let mut stats = FrameStats {
            samples: Some(Vec::new()),
            ..FrameStats::default()
        };
        assert_eq!(stats.summary(), None, "no frames, no figures");
        // Ten slow warm-up frames, then 90 frames of 1..=90 ms.
        let samples = stats.samples.as_mut().unwrap();
        samples.extend((0..10).map(|_| (1000.0, 0.5)));
        samples.extend((1..=90).map(|ms| (ms as f32, 0.5)));
        let summary = stats.summary().unwrap();
        assert_eq!(
            summary,
            "frame time: median 46.0 ms, p90 81.0 ms (ui median 0.5 ms) over 90 frames"
        );
    }
}
