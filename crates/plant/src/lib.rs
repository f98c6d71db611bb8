//! The Yamaha R-50 helicopter: model parameter files, the linear model they give, and (later)
//! the plant node that flies it.
#![deny(unsafe_code)]

pub mod config_file;
pub mod fig1;
pub mod model;
pub mod node;
pub mod params;
pub mod report;
pub mod run;
pub mod sensor;
pub mod servo;
pub mod sim;
pub mod source;
pub mod uncertain;

pub use model::{R50Model, Structure};
pub use params::{ModelParams, ParamEntry, Section};
pub use source::{ModelFileError, load_model};
