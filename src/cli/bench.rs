//! `shadelab bench`: runs [`crate::bench`] with progress on stderr and writes its files.

use std::ops::ControlFlow;

use super::args::BenchArgs;
use super::progress::{Interrupted, Progress, interrupted};
use crate::bench::Step;

/// Runs the bench; returns what to print.
pub fn run(b: &BenchArgs) -> anyhow::Result<String> {
    for name in crate::bench::OUTPUT_FILES {
        let path = b.out.join(name);
        if path.exists() && !b.force {
            anyhow::bail!(
                "{}: already exists (use --force to overwrite)",
                path.display()
            );
        }
    }
    super::progress::catch_interrupts();
    let mut bar: Option<Progress> = None;
    let mut measured = (0, 0);
    let mut skips_timed = 0;
    let report = crate::bench::run_all(b.quick, |step| {
        match step {
            Step::Configuration { done, total, row } => {
                measured = (done, total);
                let bar = bar.get_or_insert_with(|| {
                    let bar = Progress::new("shadelab bench", total, "configurations");
                    bar.println(&format!(
                        "shadelab bench: {total} configurations ({}), then the skips",
                        if b.quick { "--quick" } else { "full sweep" }
                    ));
                    bar
                });
                bar.println(&format!(
                    "[{done}/{total}] {} level {} {} {} {}x{}: {:.2} ms, RMSE {:.3}",
                    row.mesh,
                    row.level,
                    row.mode.label(),
                    row.renderer,
                    row.width,
                    row.height,
                    row.time_ms,
                    row.rmse
                ));
                bar.advance(done);
                if done == total {
                    bar.message("timing the skips");
                    bar.plain("shadelab bench: timing the skips");
                }
            }
            Step::SkipFrame => {}
            Step::Skip(row) => {
                skips_timed += 1;
                if let Some(bar) = &bar {
                    bar.println(&format!(
                        "[skip {skips_timed}] {} ({}): {:.2} ms with, {:.2} ms without",
                        row.skip, row.scene, row.with_ms, row.without_ms
                    ));
                }
            }
        }
        if interrupted() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    // Ctrl+C is seen here, before any file is written.
    if interrupted() {
        let (done, total) = measured;
        let when = if total > 0 && done == total {
            format!(" while timing the skips ({skips_timed} timed)")
        } else {
            format!(" after {done} of {total} configurations")
        };
        return Err(Interrupted {
            command: "bench",
            when,
        }
        .into());
    }
    let report = report?;
    drop(bar);
    let orders = crate::bench::write(&b.out, &report, b.force)?;
    for line in &orders {
        println!("convergence order, {line}");
    }
    Ok(format!(
        "wrote {} ({} configurations, {} skips)",
        crate::bench::OUTPUT_FILES
            .map(|f| b.out.join(f).display().to_string())
            .join(", "),
        report.rows.len(),
        report.skips.len()
    ))
}
