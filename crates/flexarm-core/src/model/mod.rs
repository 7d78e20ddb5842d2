//! The general elastic two-link arm: kinematics, energies, equations of motion.
pub mod arm;
pub mod cholesky;
pub mod driven;
pub mod dynamics;
pub mod foreshortening;
pub mod geometric_jacobian;
pub mod inertia;
pub mod inverse_dynamics;
pub mod jacobians;
pub mod kernel;
pub mod kinematics;
pub mod layout;
pub mod linearize;
pub mod mass_bias;
pub mod observe;
pub mod rates;
pub mod rigid;
pub mod scalar;
pub mod section;
pub mod spec;
pub mod support;
pub mod tip_body;
pub mod torsion_table;

pub use arm::{ArmModel, BuildError};
pub use dynamics::{Dynamics, DynamicsError, Energy, Workspace};
pub use kernel::{Kernel, KernelError, KernelInfo};
pub use spec::{ModelKind, ModelSpec};
