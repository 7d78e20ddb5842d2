//! placeholder until the params module lands
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError { pub key: String, pub value: String, pub allowed: String }
