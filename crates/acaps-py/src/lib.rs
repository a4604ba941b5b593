//! Python bindings for acaps (`import acaps`).
//!
//! Placeholder module: the Python issue adds the API (simulate, corridor,
//! gamma, compare) on top of `acaps-core`. Physics never lives here.

use pyo3::prelude::*;

/// The compiled extension module `acaps._acaps`.
#[pymodule]
fn _acaps(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
