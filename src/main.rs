//! `shadelab`: flat, Gouraud and Phong shading side by side, measured against the exact
//! surface.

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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => {
            use clap::CommandFactory;
            let _ = Cli::command().print_help();
            println!("\nExample: shadelab compare assets/scenes/default.toml -o compare.png");
            return ExitCode::SUCCESS;
        }
        Some(Command::Render(args)) => commands::render(&args),
        Some(Command::Compare(args)) => commands::compare(&args),
    };
    match result {
        Ok(message) => {
            println!("{message}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("shadelab: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
