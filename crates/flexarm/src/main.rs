//! The `flexarm` command line.
//!
//! `flexarm` with no arguments runs the built-in default job (the thesis arm, TFTFEL,
//! released at rest from 15 / 15 deg in static equilibrium, 2 s, into
//! `flexarm-out/default`); subcommands simulate (`run`) or report on a model (`modes`).
//! See `flexarm --help`.

mod control_args;
mod error;
mod metrics_report;
mod model_args;
mod modes_cmd;
mod output;
mod plot;
mod plots_out;
mod run_cmd;
mod run_summary;
mod sim_args;

use clap::{Args, Parser, Subcommand};
use control_args::ControlArgs;
use error::CliError;
use model_args::ModelArgs;
use sim_args::SimArgs;

/// Output folder of `flexarm run` without `--out`.
const RUN_OUT: &str = "flexarm-out/run";
/// Output folder of the default job (`flexarm` with no arguments).
const DEFAULT_OUT: &str = "flexarm-out/default";

/// Simulator of two-link robot arms with elastic links (Hinds 1988).
///
/// Without a subcommand, runs the default job: thesis preset, TFTFEL, 1 mode per field,
/// 1 kg eccentric payload, released at rest from 15 / 15 deg in static equilibrium,
/// 2 s with output every 0.002 s, method auto, written to flexarm-out/default.
#[derive(Parser, Debug)]
#[command(
    version,
    about,
    long_about = None,
    after_help = "Without a command, runs the default job: thesis preset, TFTFEL, 1 mode per field, \
1 kg eccentric payload, released at rest from 15 / 15 deg in static equilibrium, 2 s, \
output every 0.002 s, method auto, written to flexarm-out/default."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

// Parsed once per process: the size difference between the variants does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand, Debug)]
enum Command {
    /// Simulate the arm and write timeseries.csv and summary.json into an output folder.
    ///
    /// Example: flexarm run --model ttfel --end-time 1 --torque-table tau.csv --out runs/a
    Run {
        #[command(flatten)]
        model: ModelArgs,
        #[command(flatten)]
        sim: SimArgs,
        #[command(flatten)]
        control: ControlArgs,
    },
    /// Section properties, tip bodies, mode eigenvalues and natural frequencies.
    ///
    /// Example: flexarm modes --preset thesis --model tftfel --bending-modes 2 --json
    Modes {
        #[command(flatten)]
        model: ModelArgs,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
}

fn modes(model: &ModelArgs, json: bool) -> Result<(), CliError> {
    let m = model.build()?;
    let r = modes_cmd::report(&m)?;
    if json {
        let text =
            serde_json::to_string_pretty(&r).map_err(|e| CliError::failure(e.to_string()))?;
        println!("{text}");
    } else {
        print!("{}", modes_cmd::render_text(&r));
    }
    Ok(())
}

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Some(Command::Run {
            model,
            sim,
            control,
        }) => run_cmd::run(model, sim, control, RUN_OUT),
        Some(Command::Modes { model, json }) => modes(model, *json),
        None => {
            let model = defaults::<ModelArgs>();
            let mut sim = defaults::<SimArgs>();
            sim.end_time = 4.0;
            let mut control = defaults::<ControlArgs>();
            control.controller = "ijc".into();
            control.goal_deg = Some(vec![45.0, 45.0]);
            run_cmd::run(&model, &sim, &control, DEFAULT_OUT)
        }
    };
    if let Err(e) = result {
        eprintln!("flexarm: {e}");
        std::process::exit(e.code);
    }
}

/// Options at their defaults (as if no flag were given).
fn defaults<T: Args>() -> T {
    #[derive(Parser)]
    struct Wrap<U: Args> {
        #[command(flatten)]
        inner: U,
    }
    Wrap::<T>::parse_from(["flexarm"]).inner
}
