//! Control laws for the R-50 tracking loop — LQI, LQGI, H2, H∞ and mixed H2/H∞ — compiled to one
//! discrete runtime form, and (later) the controller node that runs them.
#![deny(unsafe_code)]

pub mod design;
pub mod lqi;
pub mod runtime;

pub use design::{Design, DesignWeights, Kind};
pub use runtime::{DiscreteController, Measurement, RuntimeForm};
