//! ssgi-tools: the `ssgi` command-line program.
//!
//! `ssgi gbuffer | truth | compare | report | bench`, see DESIGN.md. Errors are reported with
//! their chain of causes and a non-zero exit; nothing a user gives is unwrapped, and no output
//! file is written unless the whole computation succeeded.

pub mod check;
mod cli;
mod commands;
pub mod lab_views;
mod machine;
mod output;
mod progress;
mod scenes;
pub mod techniques;
mod timing;
mod views;

use std::process::ExitCode;

use clap::Parser;

pub use crate::cli::Cli;
pub use crate::scenes::{resolve_scene, scenes_dir};

/// Run the program with the process arguments.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            for cause in e.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::FAILURE
        }
    }
}
