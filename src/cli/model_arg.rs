//! `--model`: which equations `solve` and `sweep` integrate.

use clap::ValueEnum;
use gearhbm_core::response::ModelKind;

/// The model of `solve` and `sweep`.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// The SDOF equation in the DTE; bearing motion by one-way coupling.
    #[default]
    Sdof,
    /// The 6DOF model by shooting (needs --method time, an explicit --order and
    /// [bearings]).
    #[value(name = "6dof")]
    Sixdof,
}

impl From<ModelArg> for ModelKind {
    fn from(m: ModelArg) -> Self {
        match m {
            ModelArg::Sdof => ModelKind::Sdof,
            ModelArg::Sixdof => ModelKind::SixDof,
        }
    }
}
