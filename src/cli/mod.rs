//! The command line: `shadelab render|compare|animate|explain|check|view|bench` (native
//! only; in the browser `main` starts the viewer instead). Every argument is in [`args`];
//! each subcommand's work is in the file of its name.

mod animate;
pub mod args;
mod bench;
mod check;
mod explain;
mod progress;
mod render;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use args::{
    AnimateArgs, BenchArgs, CheckArgs, CompareArgs, ExplainArgs, RenderArgs, ViewCommandArgs,
};
use progress::Interrupted;
pub use render::LabRefused;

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
    Animate(AnimateArgs),
    /// Explain one pixel: the illumination equation with its numbers filled in, for flat,
    /// Gouraud and Phong (text, or one JSON object with --json).
    Explain(ExplainArgs),
    /// The shader lab: render a student's GLSL vertex and fragment shader beside a built-in
    /// target and say how close it is (exit 0 matches, 1 does not match, 2 does not compile);
    /// --submissions DIR grades a folder of them into a CSV.
    Check(CheckArgs),
    /// Open the viewer (the default) on a scene (.toml) or a mesh (.obj).
    View(ViewCommandArgs),
    /// Run time against error: every mode x tessellation x renderer, scored against the
    /// analytic surface, and what each skip saves; writes DIR/bench.csv, bench.md, bench.png
    /// and skips.csv.
    Bench(BenchArgs),
}

/// Parses the command line, runs the subcommand and prints its result or error; the exit
/// status is 2 for a custom shader that cannot run, 130 for a run stopped by Ctrl+C (one
/// line saying so), 1 for any other error.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => crate::viewer::run(crate::viewer::ViewArgs::default()).map(|()| String::new()),
        Some(Command::View(v)) => {
            if let Some(path) = v.screenshot.as_deref().filter(|p| p.exists() && !v.force) {
                eprintln!(
                    "shadelab: error: {}: already exists (use --force to overwrite)",
                    path.display()
                );
                return ExitCode::FAILURE;
            }
            let args = crate::viewer::ViewArgs {
                path: v.path,
                screenshot: v.screenshot,
                exit_after_frames: v.exit_after_frames,
                force: v.force,
                cpu: v.renderer == crate::backend::RendererChoice::Cpu,
                software_gpu: None,
                gpu_panels: v.renderer == crate::backend::RendererChoice::Gpu,
                lesson: v.lesson.map(|n| n as usize),
                frame_stats: v.frame_stats,
                orbit_each_frame_deg: v.orbit_each_frame,
                example: None,
                exercise: v.exercise,
                shaders: v.vertex.zip(v.fragment),
                panic_after_frames: v.panic_after_frames,
                gpu_error_after_frames: v.gpu_error_after_frames,
                race_cpu_handicap_ms: v.race_cpu_handicap_ms,
                soak: v.soak,
                export_dir: v.export_dir,
            };
            crate::viewer::run(args).map(|()| String::new())
        }
        Some(Command::Check(args)) => return check::run(&args),
        Some(Command::Render(args)) => render::render(&args),
        Some(Command::Bench(b)) => bench::run(&b),
        Some(Command::Compare(args)) => render::compare(&args),
        Some(Command::Explain(args)) => explain::run(&args),
        Some(Command::Animate(args)) => animate::run(&args),
    };
    match result {
        Ok(message) => {
            if !message.is_empty() {
                println!("{message}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            if let Some(interrupted) = e.downcast_ref::<Interrupted>() {
                eprintln!("{interrupted}");
                return ExitCode::from(Interrupted::EXIT_STATUS);
            }
            eprintln!("shadelab: error: {e:#}");
            // A custom shader that does not compile or finds no GPU: as `shadelab check`.
            if e.downcast_ref::<LabRefused>().is_some() {
                return ExitCode::from(2);
            }
            ExitCode::FAILURE
        }
    }
}
