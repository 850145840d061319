//! On a software adapter (lavapipe, SwiftShader, WARP), which draws the panels faster: the
//! CPU rasterizer or the adapter. Measured once, on the first frame that shows shaded
//! panels: that frame's panels drawn again on each, a few times in turn, and the faster by
//! the median frame draws them from then on. `--renderer cpu` and `--renderer gpu` skip the
//! measurement and choose.
//!
//! A frame of the race is what an orbiting frame costs each: every shaded panel of the
//! view, the CPU rasterizer's coverage pass once for them all (it is forgotten between
//! frames, as a moving camera makes it), the adapter's panels rendered and read back into
//! the images the window shows. Where the window itself is on the adapter (wgpu's window:
//! WARP, SwiftShader), the adapter's panels are timed the same way, read back, though a win
//! then draws them (and the teaching views) as paint callbacks, with no read-back and no
//! texture upload: there the race is a proxy for the frame, not the frame itself.
//!
//! It runs once: a mesh opened later keeps the choice made on the start scene.

use web_time::Instant;

use anyhow::Result;

/// Frames timed on each renderer, after one frame each that is not (the adapter's first
/// compiles its pipelines; the CPU's allocates its buffers).
pub const ROUNDS: usize = 3;

/// The timed rounds stop after the first that ends past this much time (milliseconds,
/// from the first timed frame): a big mesh's frames are slow enough to decide on, and the
/// window waits for the race.
pub const BUDGET_MS: f64 = 250.0;

/// The median frame of each renderer, in milliseconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RaceResult {
    pub cpu_ms: f64,
    pub gpu_ms: f64,
}

impl RaceResult {
    /// Whether the adapter was the faster (the CPU rasterizer keeps a tie).
    #[must_use]
    pub fn gpu_wins(&self) -> bool {
        self.gpu_ms < self.cpu_ms
    }

    /// The status line's words: the two frames, the faster first, and `gpu`, the adapter's
    /// name.
    #[must_use]
    pub fn summary(&self, gpu: &str) -> String {
        let (cpu, adapter) = (format_ms(self.cpu_ms), format_ms(self.gpu_ms));
        if self.gpu_wins() {
            format!("{adapter} a frame against the CPU rasterizer's {cpu}, measured at start")
        } else {
            format!("{cpu} a frame against {gpu}'s {adapter}, measured at start")
        }
    }
}

/// Where the race stands.
#[derive(Clone, Debug, PartialEq)]
pub enum RaceState {
    /// No race: not a software adapter, the browser, or `--renderer` chose.
    NotRun,
    /// To run on the next frame that shows shaded panels.
    Pending,
    Done(RaceResult),
    /// The adapter could not draw the panels (why): the CPU rasterizer keeps them.
    Failed(String),
}

impl RaceState {
    /// Whether the adapter won, so that it draws the shaded panels.
    #[must_use]
    pub fn gpu_won(&self) -> bool {
        matches!(self, Self::Done(result) if result.gpu_wins())
    }
}

/// Runs the race: `frame(on_gpu)` draws the frame's panels on the adapter (`true`) or the
/// CPU rasterizer, and `now_ms` reads a clock in milliseconds. One frame on each first,
/// untimed; then [`ROUNDS`] on each, taking turns (which goes first alternates, so that
/// neither always runs on the caches the other warmed), or fewer where a round ends past
/// [`BUDGET_MS`]. The first error ends it.
pub fn race(
    mut frame: impl FnMut(bool) -> Result<()>,
    mut now_ms: impl FnMut() -> f64,
) -> Result<RaceResult> {
    frame(false)?;
    frame(true)?;
    let (mut cpu, mut gpu) = (Vec::with_capacity(ROUNDS), Vec::with_capacity(ROUNDS));
    let first = now_ms();
    for round in 0..ROUNDS {
        for on_gpu in [round % 2 == 1, round % 2 == 0] {
            let start = now_ms();
            frame(on_gpu)?;
            let ms = now_ms() - start;
            if on_gpu { &mut gpu } else { &mut cpu }.push(ms);
        }
        if now_ms() - first > BUDGET_MS {
            break;
        }
    }
    Ok(RaceResult {
        cpu_ms: median(&mut cpu),
        gpu_ms: median(&mut gpu),
    })
}

/// A clock for [`race`]: milliseconds since it was made.
pub fn wall_clock_ms() -> impl FnMut() -> f64 {
    let start = Instant::now();
    move || start.elapsed().as_secs_f64() * 1000.0
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn format_ms(ms: f64) -> String {
    if ms < 10.0 {
        format!("{ms:.1} ms")
    } else {
        format!("{ms:.0} ms")
    }
}

#[cfg(test)]
mod tests {
    use std::cell::Cell;

    use super::*;

    /// A race whose frames take the times in `cpu` and `gpu` (warm-up first) on a clock
    /// that only the frames advance; also returns the order the frames ran in.
    fn run(cpu: &[f64], gpu: &[f64]) -> (Result<RaceResult>, Vec<bool>) {
        let clock = Cell::new(0.0);
        let (mut cpu, mut gpu) = (cpu.iter(), gpu.iter());
        let mut order = Vec::new();
        let result = race(
            |on_gpu| {
                order.push(on_gpu);
                let next = if on_gpu { gpu.next() } else { cpu.next() };
                clock.set(clock.get() + next.expect("no more frames than planned"));
                Ok(())
            },
            || clock.get(),
        );
        (result, order)
    }

    /// The medians of the timed frames decide; the warm-up frames (here the slowest by
    /// far, as the adapter's first is while it compiles) count for nothing.
    #[test]
    fn the_median_timed_frames_decide_and_the_warm_up_is_not_counted() {
        let (result, order) = run(&[50.0, 4.0, 9.0, 5.0], &[900.0, 3.0, 2.0, 30.0]);
        assert_eq!(
            result.unwrap(),
            RaceResult {
                cpu_ms: 5.0,
                gpu_ms: 3.0
            }
        );
        // Warm-up CPU then adapter; then the CPU first, the adapter first, the CPU first.
        assert_eq!(order, [false, true, false, true, true, false, false, true]);
        let (result, _) = run(&[1.0, 4.0, 4.0, 4.0], &[1.0, 6.0, 1.0, 7.0]);
        let result = result.unwrap();
        assert!(!result.gpu_wins(), "{result:?}");
        assert!(
            RaceState::Done(RaceResult {
                cpu_ms: 2.0,
                gpu_ms: 1.0
            })
            .gpu_won()
        );
        assert!(
            !RaceState::Done(RaceResult {
                cpu_ms: 1.0,
                gpu_ms: 1.0
            })
            .gpu_won()
        );
        assert!(!RaceState::Failed("no device".into()).gpu_won());
        assert!(!RaceState::Pending.gpu_won());
    }

    /// Frames slow enough that a round ends past the budget: that round decides, and no
    /// more run (the planned frames would run out if they did).
    #[test]
    fn slow_frames_stop_the_race_after_the_round_past_the_budget() {
        let slow = 0.4 * BUDGET_MS;
        let (result, order) = run(&[1.0, slow, slow], &[1.0, 2.0 * slow, slow]);
        assert_eq!(
            result.unwrap(),
            RaceResult {
                cpu_ms: slow,
                gpu_ms: 2.0 * slow
            }
        );
        assert_eq!(order.len(), 4, "the warm-ups and one round: {order:?}");
        // Under the budget after one round, past it after the second.
        let (result, order) = run(&[1.0, slow, 2.0 * slow, 1.0], &[1.0, slow / 2.0, 1.0, 1.0]);
        assert_eq!(order.len(), 6, "the warm-ups and two rounds: {order:?}");
        let result = result.unwrap();
        assert_eq!(
            result.gpu_ms,
            slow / 2.0,
            "of two frames, the slower: {result:?}"
        );
        assert!(result.gpu_wins());
    }

    /// A frame that fails ends the race with its error, and nothing after it runs.
    #[test]
    fn a_failing_frame_ends_the_race_with_its_error() {
        let mut frames = 0;
        let result = race(
            |on_gpu| {
                frames += 1;
                if on_gpu {
                    anyhow::bail!("device lost")
                }
                Ok(())
            },
            || 0.0,
        );
        assert_eq!(result.unwrap_err().to_string(), "device lost");
        assert_eq!(
            frames, 2,
            "the CPU's warm-up, then the adapter's, which failed"
        );
    }

    /// The status line names the faster first, with both frames.
    #[test]
    fn the_summary_names_both_frames_the_faster_first() {
        let cpu_won = RaceResult {
            cpu_ms: 4.31,
            gpu_ms: 31.0,
        };
        assert_eq!(
            cpu_won.summary("llvmpipe"),
            "4.3 ms a frame against llvmpipe's 31 ms, measured at start"
        );
        let gpu_won = RaceResult {
            cpu_ms: 12.0,
            gpu_ms: 3.0,
        };
        assert_eq!(
            gpu_won.summary("llvmpipe"),
            "3.0 ms a frame against the CPU rasterizer's 12 ms, measured at start"
        );
    }
}
