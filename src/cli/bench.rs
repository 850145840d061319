//! `shadelab bench`: runs [`crate::bench`] with progress on stderr and writes its files.

use super::args::BenchArgs;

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
    let report = crate::bench::run_all(b.quick, |done, total, row| {
        if done == 1 {
            eprintln!(
                "shadelab bench: {total} configurations ({}), then the skips",
                if b.quick { "--quick" } else { "full sweep" }
            );
        }
        eprintln!(
            "[{done}/{total}] {} level {} {} {} {}x{}: {:.2} ms, RMSE {:.3}",
            row.mesh,
            row.level,
            row.mode.label(),
            row.renderer,
            row.width,
            row.height,
            row.time_ms,
            row.rmse
        );
    })?;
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
