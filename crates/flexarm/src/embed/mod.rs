//! The library for front ends other than the command line (the Python package): scenarios
//! given as a file, TOML text or a table with overrides as key-value pairs ([`source`]),
//! run folders written from an in-memory run ([`folder`]), and in-memory sweeps
//! ([`crate::sweep::memory`]). Everything goes through the same loading, checks, messages
//! and outputs as `flexarm run` and `flexarm sweep`, so both give the same numbers.

pub mod folder;
pub mod source;
