//! Generic code traced into straight-line code and compiled in process.
//!
//! [`Traced`] is a scalar that records what generic code (written once over
//! `model::scalar::Real`) does with it; [`trace()`] turns one run into a [`Tape`] (folded,
//! with shared subexpressions, pruned to the outputs), which [`Tape::eval`] interprets and
//! [`Compiled`] turns into machine code with Cranelift. Below `model`: it knows nothing of the
//! physics (`model::kernel` traces the model's terms and Jacobian with it).
pub mod dual_num;
pub mod jit;
pub mod op;
pub mod tape;
pub mod trace;

pub use jit::{Allocation, Compiled, JitError};
pub use op::{Binary, Op, Unary};
pub use tape::{Tape, TapeCounts};
pub use trace::{trace, Traced};

#[cfg(test)]
mod tests;
