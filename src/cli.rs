//! The command line: `shadelab render|compare|animate|explain|view|bench` (native only;
//! in the browser `main` starts the viewer instead).

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use shadelab::commands::{self, CompareArgs, RenderArgs};

#[derive(Parser)]
#[command(name = "shadelab", version, about = "Flat, Gouraud and Phong shading side by side, measured against the exact surface", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Render one shading mode of a scene to a PNG (the scene is embedded in the PNG).
    Render(RenderArgs),
    /// Render flat, Gouraud and Phong side by side, labelled, into one PNG.
    Compare(CompareArgs),
    /// An animation for slides: a sweep (orbit, light, tessellation, shininess) as an
    /// animated PNG, numbered PNGs in a folder, or MP4/WebM through ffmpeg.
    Animate(shadelab::animate::AnimateArgs),
    /// Explain one pixel: the illumination equation with its numbers filled in, for flat,
    /// Gouraud and Phong (text, or one JSON object with --json).
    Explain(shadelab::explain::ExplainArgs),
    /// The shader lab: render a student's GLSL vertex and fragment shader beside a built-in
    /// target and say how close it is (exit 0 matches, 1 does not match, 2 does not compile);
    /// --submissions DIR grades a folder of them into a CSV.
    Check(shadelab::lab::check_command::CheckArgs),
    /// Open the viewer (the default) on a scene (.toml) or a mesh (.obj).
    View(ViewCommand),
    /// Run time against error: every mode x tessellation x renderer, scored against the
    /// analytic surface, and what each skip saves; writes DIR/bench.csv, bench.md, bench.png
    /// and skips.csv.
    Bench(BenchCommand),
}

#[derive(clap::Args)]
struct BenchCommand {
    /// One resolution (256x256) and 3 frames a configuration instead of three (256, 512,
    /// 1024) and 28, 14 and 7: 90 configurations instead of 270 with a GPU.
    #[arg(long)]
    quick: bool,
    /// Folder for the results (created if missing).
    #[arg(long, value_name = "DIR")]
    out: std::path::PathBuf,
    /// Replace the result files if they exist.
    #[arg(long)]
    force: bool,
}

#[derive(clap::Args)]
struct ViewCommand {
    /// A scene (.toml) or a mesh (.obj); without it, the last session's setup.
    path: Option<std::path::PathBuf>,
    /// Take an in-app screenshot after --exit-after-frames frames, write it here, and exit.
    #[arg(long, value_name = "OUT.png")]
    screenshot: Option<std::path::PathBuf>,
    /// Exit after this many frames (with --screenshot: take it then).
    #[arg(long, value_name = "N")]
    exit_after_frames: Option<u64>,
    /// Overwrite the screenshot file if it exists.
    #[arg(long)]
    force: bool,
    /// Open lesson N of the Lessons menu (1 to 10).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=10))]
    lesson: Option<u32>,
    /// Open the Shader lab on exercise N (1 to 9): its scene, target and starter shaders.
    #[arg(long, value_name = "N")]
    exercise: Option<usize>,
    /// Draw this GLSL vertex shader as "my shader" in the fourth panel (with --fragment).
    #[arg(long, value_name = "V.vert", requires = "fragment")]
    vertex: Option<std::path::PathBuf>,
    /// The fragment shader of --vertex.
    #[arg(long, value_name = "F.frag", requires = "vertex")]
    fragment: Option<std::path::PathBuf>,
    /// Print the median and 90th-percentile frame times when the run ends (with
    /// --exit-after-frames: a rerunnable measurement; the first tenth is warm-up).
    #[arg(long)]
    frame_stats: bool,
    /// Turn the camera by this many degrees every frame, as a steady orbit drag would (to
    /// measure frames in which every panel must be redrawn).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    orbit_each_frame: Option<f32>,
    /// `cpu` draws the panels with shading-core's rasterizer (on an OpenGL window).
    #[arg(long, value_enum, default_value_t = shadelab::backend::RendererChoice::Auto)]
    renderer: shadelab::backend::RendererChoice,
}

fn run_bench(b: &BenchCommand) -> anyhow::Result<String> {
    for name in shadelab::bench::OUTPUT_FILES {
        let path = b.out.join(name);
        if path.exists() && !b.force {
            anyhow::bail!(
                "{}: already exists (use --force to overwrite)",
                path.display()
            );
        }
    }
    let report = shadelab::bench::run_all(b.quick, |done, total, row| {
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
    let orders = shadelab::bench::write(&b.out, &report, b.force)?;
    for line in &orders {
        println!("convergence order, {line}");
    }
    Ok(format!(
        "wrote {} ({} configurations, {} skips)",
        shadelab::bench::OUTPUT_FILES
            .map(|f| b.out.join(f).display().to_string())
            .join(", "),
        report.rows.len(),
        report.skips.len()
    ))
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => {
            shadelab::viewer::run(shadelab::viewer::ViewArgs::default()).map(|()| String::new())
        }
        Some(Command::View(v)) => {
            if let Some(path) = v.screenshot.as_deref().filter(|p| p.exists() && !v.force) {
                eprintln!(
                    "shadelab: error: {}: already exists (use --force to overwrite)",
                    path.display()
                );
                return ExitCode::FAILURE;
            }
            let args = shadelab::viewer::ViewArgs {
                path: v.path,
                screenshot: v.screenshot,
                exit_after_frames: v.exit_after_frames,
                force: v.force,
                cpu: v.renderer == shadelab::backend::RendererChoice::Cpu,
                lesson: v.lesson.map(|n| n as usize),
                frame_stats: v.frame_stats,
                orbit_each_frame_deg: v.orbit_each_frame,
                example: None,
                exercise: v.exercise,
                shaders: v.vertex.zip(v.fragment),
            };
            shadelab::viewer::run(args).map(|()| String::new())
        }
        Some(Command::Check(args)) => return shadelab::lab::check_command::run(&args),
        Some(Command::Render(args)) => commands::render(&args),
        Some(Command::Bench(b)) => run_bench(&b),
        Some(Command::Compare(args)) => commands::compare(&args),
        Some(Command::Explain(args)) => shadelab::explain::explain(&args),
        Some(Command::Animate(args)) => shadelab::animate::animate(&args),
    };
    match result {
        Ok(message) => {
            if !message.is_empty() {
                println!("{message}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("shadelab: error: {e:#}");
            // A custom shader that does not compile or finds no GPU: as `shadelab check`.
            if e.downcast_ref::<commands::LabRefused>().is_some() {
                return ExitCode::from(2);
            }
            ExitCode::FAILURE
        }
    }
}
