//! Serialization helpers shared by the sagittal result types (feature `serde`): eigenvalues
//! as `[{"re", "im"}]` in their unit (1/s, or dimensionless for a one-period map), and
//! stability boundaries as one text value `"value:stable_above;…"`, so that a CSV row keeps
//! one cell per boundary list (the keys and values the CLI has always printed).

use nalgebra::Complex;
use serde::ser::{SerializeSeq, Serializer};
use serde::Serialize;

use super::closed_loop::Boundary;

/// An eigenvalue as serialized.
#[derive(Serialize)]
struct Eigenvalue {
    re: f64,
    im: f64,
}

/// `[{"re": …, "im": …}, …]`.
pub(crate) fn eigenvalues<S: Serializer>(ev: &[Complex<f64>], s: S) -> Result<S::Ok, S::Error> {
    let mut seq = s.serialize_seq(Some(ev.len()))?;
    for z in ev {
        seq.serialize_element(&Eigenvalue { re: z.re, im: z.im })?;
    }
    seq.end()
}

/// As [`eigenvalues`], for a field that is skipped when `None`.
pub(crate) fn some_eigenvalues<S: Serializer>(ev: &Option<Vec<Complex<f64>>>, s: S) -> Result<S::Ok, S::Error> {
    eigenvalues(ev.as_deref().unwrap_or(&[]), s)
}

/// The boundaries as one text: `"5.746…:stable_above;…"` (the value in shortest round-trip
/// form), empty when there are none.
pub(crate) fn boundaries<S: Serializer>(b: &[Boundary], s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&boundary_list(b))
}

/// As [`boundaries`], for a field that is skipped when `None`.
pub(crate) fn some_boundaries<S: Serializer>(b: &Option<Vec<Boundary>>, s: S) -> Result<S::Ok, S::Error> {
    boundaries(b.as_deref().unwrap_or(&[]), s)
}

fn boundary_list(b: &[Boundary]) -> String {
    b.iter().map(|x| format!("{:?}:{}", x.value, if x.stable_above { "stable_above" } else { "stable_below" })).collect::<Vec<_>>().join(";")
}
