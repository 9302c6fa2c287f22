//! The dissertation's tables recomputed (`glidefish::study`), as the library's serializable
//! results (the Python layer flattens them into the CLI's JSON keys).

use pyo3::prelude::*;

use crate::errors::bad;
use crate::json::to_py;

/// Table 5.2 reproduced with the built-in miniature glider (`study::table_5_2::compare`).
#[pyfunction]
pub fn _table_5_2(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let v = glidefish::vehicle::builtin::load("miniature-glider").map_err(|e| bad(e.to_string()))?;
    let rows = glidefish::reference::table_5_2().map_err(|e| bad(e.to_string()))?;
    let opts = glidefish::equilibrium::NewtonOptions::default();
    let t = py.detach(|| glidefish::study::table_5_2::compare(&v, &rows, &opts));
    to_py(py, &serde_json::to_value(&t).map_err(|e| bad(e.to_string()))?)
}
