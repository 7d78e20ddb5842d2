//! The `flexarm` command line.
//!
//! `flexarm` with no arguments runs the built-in default job; subcommands
//! report on a model (`modes`). See `flexarm --help`.

mod error;
mod model_args;
mod modes_cmd;

use clap::{Parser, Subcommand};
use error::CliError;
use model_args::ModelArgs;

/// Simulator of two-link robot arms with elastic links (Hinds 1988).
#[derive(Parser, Debug)]
#[command(version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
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
        Some(Command::Modes { model, json }) => modes(model, *json),
        None => {
            let defaults = ModelArgs::parse_default();
            modes(&defaults, false)
        }
    };
    if let Err(e) = result {
        eprintln!("flexarm: {e}");
        std::process::exit(e.code);
    }
}

impl ModelArgs {
    /// The default model options (as if no flag were given).
    fn parse_default() -> Self {
        #[derive(Parser)]
        struct Wrap {
            #[command(flatten)]
            m: ModelArgs,
        }
        Wrap::parse_from(["flexarm"]).m
    }
}
