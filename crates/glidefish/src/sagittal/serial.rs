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

/// A matrix as its rows, `[[a11, a12, …], …]`.
pub(crate) fn matrix<R: nalgebra::Dim, C: nalgebra::Dim, St: nalgebra::RawStorage<f64, R, C>, S: Serializer>(m: &nalgebra::Matrix<f64, R, C, St>, s: S) -> Result<S::Ok, S::Error> {
    let mut seq = s.serialize_seq(Some(m.nrows()))?;
    for i in 0..m.nrows() {
        let row: Vec<f64> = (0..m.ncols()).map(|j| m[(i, j)]).collect();
        seq.serialize_element(&row)?;
    }
    seq.end()
}

/// A stability verdict: `{"eigenvalues", "stable", "spectral_abscissa", "slowest_time_constant"}`
/// (1/s, s).
pub(crate) fn stability<S: Serializer>(st: &crate::stability::Stability, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Verdict<'a> {
        #[serde(serialize_with = "eigenvalues")]
        eigenvalues: &'a [Complex<f64>],
        stable: bool,
        spectral_abscissa: f64,
        slowest_time_constant: f64,
    }
    Verdict { eigenvalues: &st.eigenvalues, stable: st.stable, spectral_abscissa: st.spectral_abscissa, slowest_time_constant: st.slowest_time_constant }.serialize(s)
}

/// The Newton solve of an equilibrium: iterations, residual, condition.
pub(crate) fn newton<const N: usize, S: Serializer>(r: &crate::equilibrium::newton::NewtonReport<N>, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Report<'a> {
        x: &'a [f64],
        iterations: usize,
        residual_norm: f64,
        jacobian_condition: f64,
        damped_steps: usize,
    }
    Report { x: &r.x, iterations: r.iterations, residual_norm: r.residual_norm, jacobian_condition: r.jacobian_condition, damped_steps: r.damped_steps }.serialize(s)
}

/// The Kalman rank test of the observer.
pub(crate) fn kalman_rank<S: Serializer>(k: &crate::lti::KalmanRank, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Rank<'a> {
        rank: usize,
        states: usize,
        singular_values: &'a [f64],
        tolerance: f64,
    }
    Rank { rank: k.rank, states: k.states, singular_values: &k.singular_values, tolerance: k.tolerance }.serialize(s)
}

/// The residual of a Riccati solution.
pub(crate) fn residual<S: Serializer>(r: &crate::lti::Residual, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Res {
        frobenius: f64,
        relative: f64,
    }
    Res { frobenius: r.frobenius, relative: r.relative }.serialize(s)
}
