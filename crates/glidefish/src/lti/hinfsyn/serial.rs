//! Serde helpers of the synthesis result: matrices as row-major nested arrays, systems as
//! {"A", "B", "C", "D"}, complex numbers as {"re", "im"} objects.

use nalgebra::{Complex, DMatrix};
use serde::ser::{SerializeMap, SerializeSeq};
use serde::Serializer;

use super::super::StateSpace;

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

pub fn matrix<S: Serializer>(m: &DMatrix<f64>, s: S) -> Result<S::Ok, S::Error> {
    let r = rows(m);
    let mut seq = s.serialize_seq(Some(r.len()))?;
    for row in &r {
        seq.serialize_element(row)?;
    }
    seq.end()
}

pub fn system<S: Serializer>(g: &StateSpace, s: S) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(4))?;
    map.serialize_entry("A", &rows(g.a()))?;
    map.serialize_entry("B", &rows(g.b()))?;
    map.serialize_entry("C", &rows(g.c()))?;
    map.serialize_entry("D", &rows(g.d()))?;
    map.end()
}

/// Complex numbers (eigenvalues, poles) as `{"re", "im"}` objects, the one JSON form of
/// every output (docs/output-conventions.md).
pub fn complex_pairs<S: Serializer>(v: &[Complex<f64>], s: S) -> Result<S::Ok, S::Error> {
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for z in v {
        seq.serialize_element(&crate::equilibrium::record::Eigenvalue { re: z.re, im: z.im })?;
    }
    seq.end()
}
