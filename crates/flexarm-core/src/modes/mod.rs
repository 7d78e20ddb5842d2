//! placeholder until the modes module lands
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeFamily { ClampedFree, ClampedLoaded }
