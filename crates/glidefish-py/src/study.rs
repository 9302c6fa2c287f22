//! The dissertation's tables recomputed (`glidefish::study`), as the library's serializable
//! results: nested (`_table_5_2`) and as the flat rows the CLI writes (`_table_5_2_rows`).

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

/// Table 5.2 reproduced, one flat record per row (`study::table_5_2::FlatRow`), the rows of
/// `glidefish reproduce table-5.2 --format json`.
#[pyfunction]
pub fn _table_5_2_rows(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let v = glidefish::vehicle::builtin::load("miniature-glider").map_err(|e| bad(e.to_string()))?;
    let rows = glidefish::reference::table_5_2().map_err(|e| bad(e.to_string()))?;
    let opts = glidefish::equilibrium::NewtonOptions::default();
    let flat: Vec<_> = py.detach(|| glidefish::study::table_5_2::compare(&v, &rows, &opts).rows.iter().map(|r| r.flat()).collect());
    to_py(py, &serde_json::to_value(&flat).map_err(|e| bad(e.to_string()))?)
}
