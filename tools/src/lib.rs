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
pub use commands::bench_rays::ao_rays;
mod timing;
mod views;

use std::process::ExitCode;

use clap::Parser;

pub use crate::cli::Cli;
pub use crate::scenes::{resolve_scene, scenes_dir};

/// Run the program with the process arguments.
pub fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so printing into a pipe its reader closed (`ssgi techniques |
    // head`) panics in println!. Restore the default action, ending quietly as Unix tools do;
    // sockets are unaffected (std writes them with MSG_NOSIGNAL), so `lab --serve` survives a
    // browser that drops a connection.
    #[cfg(unix)]
    // SAFETY: signal() with SIG_DFL installs no handler; nothing else has touched SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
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
