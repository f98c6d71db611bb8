//! The plant's integration tests: the model against its check values, discretization against frozen SciPy references, and the plant node's logic.
//!
//! One test binary for the whole directory: the crates it uses are linked once.

mod c2d_scipy_refs;
mod gust_entry;
mod model_check_values;
mod model_fuzz;
mod plant_node;
mod servo_sensor;
mod uncertain_params;
