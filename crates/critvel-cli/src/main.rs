//! `critvel`: critical velocity of railway lines (command-line tool).
//!
//! Exit codes: 0 success; 1 invalid input or I/O error; 2 usage error (from clap);
//! 3 the computation ran but found no critical speed (outputs are still written).

mod case;
mod commands;
mod output;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

/// Critical velocity of high-speed railway lines: how fast a train may run over a given track and
/// ground before the ground "breaks the sound barrier".
///
/// Every subcommand reads a TOML case file in SI units (keys in docs/case-files.md) and writes
/// its outputs (CSV, JSON, PNG/SVG) into --out.
#[derive(Parser)]
#[command(name = "critvel", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Critical speed by the dispersion method (thesis ch. 4).
    ///
    /// Computes the track dispersion curve (ballasted eq. 4.1 or slab eq. 4.2) and the Rayleigh
    /// modes of the layered soil on the frequency grid, locates every crossing exactly, and
    /// reports the critical speed (lowest crossing on the fundamental mode), its frequency, the
    /// permissible speed (70 %), per-layer wave speeds and resonances, and, with line_speed, the
    /// ground Mach ratio (eq. 2.15) and track condition (Table 2.3). Writes summary.json,
    /// dispersion.csv, dispersion.png and dispersion.svg. Exits with 3 when the curves do not
    /// cross in the frequency range.
    Speed(CommonArgs),
}

#[derive(Args)]
struct CommonArgs {
    /// Case file (TOML, SI units).
    case: PathBuf,
    /// Output folder [default: out/<case file stem>/].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print the summary JSON on stdout instead of the text report (nothing else on stdout).
    #[arg(long)]
    json: bool,
}

fn out_dir(args: &CommonArgs) -> PathBuf {
    args.out.clone().unwrap_or_else(|| {
        let stem = args
            .case
            .file_stem()
            .map_or("case".into(), |s| s.to_string_lossy().into_owned());
        Path::new("out").join(stem)
    })
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Speed(args) => {
            let case = case::Case::load(&args.case)?;
            let outcome = commands::speed::run(&args.case, &case, &out_dir(&args), args.json)?;
            Ok(match outcome {
                commands::speed::Outcome::Found => ExitCode::SUCCESS,
                commands::speed::Outcome::NoCrossing => {
                    eprintln!("critvel: no critical speed found (see the message above / in summary.json)");
                    ExitCode::from(3)
                }
            })
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}
