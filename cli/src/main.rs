//! `mechano`: command-line tools around the estimator.
//!
//! `mechano calibrate` turns a rig's measurements into a calibration file
//! (TOML) that the packaging step bakes into `Mechanoreception.fmu`:
//! - the displacement experiment of Fig. 11 (P2 against measured y) gives
//!   S and P0 by the ρ method (Eq. 21/22);
//! - the force–displacement experiment of Fig. 10 gives k_a and the odd
//!   polynomial restoring force inside the working stroke;
//! - the area experiment (slider held, P1 stepped) gives A_eff of Eq. 25;
//! - a sealed-chamber step response gives τ_th (ERRATA 6);
//! - a dial indicator on the fingertip during the displacement experiment
//!   gives the linkage's R and y_C (Eq. A7), and the force experiment's
//!   vented rest gives the P1 sensor's zero offset.
//!
//! Every file is read and every fit checked before anything is written, so a
//! bad file leaves no half-written calibration behind.
//!
//! Exit codes: 0 success, 1 bad data (a file that does not parse, a fit that
//! fails, a result that cannot be written), 2 bad usage (clap's own code for
//! an unknown or misspelled option, a missing or malformed value, or a path
//! that cannot be read or created).
use clap::{CommandFactory, Parser, Subcommand};
use std::process::ExitCode;

mod area;
mod calibrate;
mod data;
mod kinematics;
mod plot;

/// The crate version and, when built from a git checkout, the commit.
const VERSION: &str = env!("MECHANO_VERSION");

const EXIT_CODES: &str = "\
Exit codes:
  0  success
  1  bad data: a file that does not parse, a fit that fails or is too poor,
     a result that cannot be written
  2  bad usage: an unknown or misspelled option, a missing or malformed value,
     a path that cannot be read or created";

#[derive(Parser, Debug)]
#[command(
    name = "mechano",
    version = VERSION,
    about = "Command-line tools for mechanoreception: calibrate a soft gripper from rig data",
    after_help = EXIT_CODES,
    propagate_version = true,
    arg_required_else_help = true
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    Calibrate(calibrate::Options),
    /// Print a shell completion script for mechano to standard output
    /// (e.g. `mechano completions bash > /etc/bash_completion.d/mechano`).
    #[command(after_help = EXIT_CODES)]
    Completions {
        /// The shell to complete for.
        shell: clap_complete::Shell,
    },
}

/// A failure of a run that parsed: bad usage (exit 2, formatted like clap's
/// own errors) or bad data (exit 1).
pub enum Failure {
    Usage(String),
    Data(String),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Calibrate(o) => calibrate::run(o),
        Command::Completions { shell } => {
            clap_complete::generate(*shell, &mut Cli::command(), "mechano", &mut std::io::stdout());
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(e)) => {
            // Formatted and exited (code 2) like clap's own usage errors.
            let mut cmd = Cli::command();
            cmd.build();
            let sub = cmd.find_subcommand_mut("calibrate").expect("calibrate is a subcommand");
            sub.error(clap::error::ErrorKind::ValueValidation, e).exit()
        }
        Err(Failure::Data(e)) => {
            eprintln!("mechano: {e}");
            ExitCode::from(1)
        }
    }
}
