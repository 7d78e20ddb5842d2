//! The `flexarm` library: scenario files, runs, sweeps and studies, behind the
//! `flexarm` command line (whose `main.rs` only parses arguments and calls these).
//!
//! * [`scenario`] reads and checks scenario files ([`scenario::load`]), merges `--set`
//!   overrides and builds the model and controller they describe;
//! * [`run_cmd`] simulates one ([`run_cmd::prepare`], [`run_cmd::Prepared::simulate`])
//!   and writes a run folder ([`run_cmd::run`]);
//! * [`sweep`] and [`study`] compose those in-memory runs;
//! * [`plot`] draws every figure; [`modes_cmd`] reports mode shapes and frequencies.

pub mod bode_cmd;
pub mod control_build;
pub mod error;
pub mod linear_cmd;
pub mod metrics_report;
pub mod modes_cmd;
pub mod modes_map;
pub mod output;
pub mod parquet_out;
pub mod plot;
pub mod plots_out;
pub mod progress;
pub mod run_cmd;
pub mod run_summary;
pub mod scenario;
pub mod shaping;
pub mod study;
pub mod sweep;
