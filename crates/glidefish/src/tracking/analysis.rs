//! The linear tracking loop of a plant G and a controller K (u = K e, e = r − y): its poles,
//! its sensitivity S = (I + GK)⁻¹ and the sensitivity bandwidth, to say what a design
//! achieves beyond its γ.

use nalgebra::{Complex, DMatrix};

use crate::lti::{LtiError, StateSpace};

/// The grid the sensitivity is scanned on: 10⁻⁴ to 10⁴ rad/s, this many points per decade.
pub const POINTS_PER_DECADE: usize = 50;
const LOW: f64 = 1e-4;
const HIGH: f64 = 1e4;
/// The level that defines the sensitivity bandwidth: σ̄(S(jω)) = 1/√2 (−3 dB).
pub const BANDWIDTH_LEVEL: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// What the loop of the linear plant with one controller does.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LoopReport {
    /// The controller's order.
    pub order: usize,
    /// The poles of the loop (plant and controller states), as `[re, im]` (1/s), by real part;
    /// `{"re", "im"}` objects in JSON.
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::equilibrium::record::pairs_as_objects"))]
    pub poles: Vec<[f64; 2]>,
    /// All poles in the open left half plane.
    pub stable: bool,
    /// σ̄(S(0)): the steady tracking error per unit reference step (worst direction).
    pub dc_sensitivity: f64,
    /// max σ̄(S(jω)) on the grid, and where (rad/s).
    pub sensitivity_peak: f64,
    pub sensitivity_peak_frequency: f64,
    /// The lowest ω (rad/s) where σ̄(S(jω)) reaches 1/√2 (references slower than that are
    /// tracked); `None` when σ̄(S) is already above 1/√2 at 10⁻⁴ rad/s (no tracking bandwidth).
    pub sensitivity_bandwidth: Option<f64>,
}

/// The loop's A matrix: plant states then controller states. The plant must be strictly
/// proper (D = 0, as the spiral plant (8.42)).
pub fn loop_matrix(plant: &StateSpace, k: &StateSpace) -> Result<DMatrix<f64>, LtiError> {
    let (n, m, p) = (plant.states(), plant.inputs(), plant.outputs());
    let nk = k.states();
    if k.inputs() != p || k.outputs() != m {
        return Err(LtiError::Dimension {
            name: "K",
            rows: k.outputs(),
            cols: k.inputs(),
            why: format!("the plant has {m} inputs and {p} outputs, so K must be {m}×{p}"),
        });
    }
    if plant.d().iter().any(|x| *x != 0.0) {
        return Err(LtiError::Dimension { name: "D", rows: p, cols: m, why: "the tracking loop needs a strictly proper plant (D = 0)".into() });
    }
    // ẋ_p = A_p x_p + B_p (C_k x_k + D_k (r − C_p x_p)), ẋ_k = A_k x_k + B_k (r − C_p x_p)
    let mut a = DMatrix::zeros(n + nk, n + nk);
    a.view_mut((0, 0), (n, n)).copy_from(&(plant.a() - plant.b() * k.d() * plant.c()));
    a.view_mut((0, n), (n, nk)).copy_from(&(plant.b() * k.c()));
    a.view_mut((n, 0), (nk, n)).copy_from(&(-k.b() * plant.c()));
    a.view_mut((n, n), (nk, nk)).copy_from(k.a());
    Ok(a)
}

/// S(jω) = (I + G(jω)K(jω))⁻¹, or `None` where I + GK is singular.
pub fn sensitivity(plant: &StateSpace, k: &StateSpace, omega: f64) -> Option<DMatrix<Complex<f64>>> {
    let l = plant.frequency_response(omega) * k.frequency_response(omega);
    let i = DMatrix::<Complex<f64>>::identity(l.nrows(), l.ncols());
    (i + l).try_inverse()
}

fn sigma_max(m: &DMatrix<Complex<f64>>) -> f64 {
    m.singular_values().iter().copied().fold(0.0, f64::max)
}

/// The loop report of `plant` with `k`.
pub fn loop_report(plant: &StateSpace, k: &StateSpace) -> Result<LoopReport, LtiError> {
    let a = loop_matrix(plant, k)?;
    let mut poles: Vec<[f64; 2]> = crate::lti::eigenvalues(&a)?.iter().map(|z| [z.re, z.im]).collect();
    poles.sort_by(|x, y| x[0].total_cmp(&y[0]).then(x[1].total_cmp(&y[1])));
    let stable = poles.iter().all(|z| z[0] < 0.0);
    let s = |w: f64| sensitivity(plant, k, w).map_or(f64::INFINITY, |m| sigma_max(&m));
    let decades = (HIGH / LOW).log10();
    let count = (decades * POINTS_PER_DECADE as f64).round() as usize;
    let grid: Vec<f64> = (0..=count).map(|i| LOW * 10f64.powf(decades * i as f64 / count as f64)).collect();
    let values: Vec<f64> = grid.iter().map(|&w| s(w)).collect();
    let (mut peak, mut at) = (0.0, 0.0);
    for (&w, &v) in grid.iter().zip(&values) {
        if v > peak {
            (peak, at) = (v, w);
        }
    }
    let bandwidth = if values[0] >= BANDWIDTH_LEVEL {
        None
    } else {
        values.iter().position(|&v| v >= BANDWIDTH_LEVEL).map(|i| {
            // bisection in log ω between the grid points that bracket the crossing
            let (mut lo, mut hi) = (grid[i - 1].ln(), grid[i].ln());
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if s(mid.exp()) >= BANDWIDTH_LEVEL {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            (0.5 * (lo + hi)).exp()
        })
    };
    Ok(LoopReport {
        order: k.states(),
        poles,
        stable,
        dc_sensitivity: s(0.0),
        sensitivity_peak: peak,
        sensitivity_peak_frequency: at,
        sensitivity_bandwidth: bandwidth,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    /// G = 1/(s+1) with K = k/s: S = s(s+1)/(s² + s + k); for k = 1 the loop poles are
    /// (−1 ± j√3)/2 and |S(jω)|² = ω²(1+ω²)/((1−ω²)² + ω²).
    #[test]
    fn an_integrator_loop_has_its_textbook_bandwidth() {
        let g = StateSpace::new(dmatrix![-1.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]).unwrap();
        let k = StateSpace::new(dmatrix![0.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]).unwrap();
        let r = loop_report(&g, &k).unwrap();
        assert!(r.stable);
        assert!((r.poles[0][0] + 0.5).abs() < 1e-12 && (r.poles[0][1].abs() - 3f64.sqrt() / 2.0).abs() < 1e-12);
        assert!(r.dc_sensitivity < 1e-12);
        // |S|² = 1/2 ⇔ 2ω²(1+ω²) = (1−ω²)² + ω² ⇔ ω⁴ + 3ω² − 1 = 0 ⇔ ω² = (√13 − 3)/2
        let want = ((13f64.sqrt() - 3.0) / 2.0).sqrt();
        assert!((r.sensitivity_bandwidth.unwrap() - want).abs() < 1e-9, "{:?} vs {want}", r.sensitivity_bandwidth);
        // no controller: S = 1 everywhere, no bandwidth
        let zero = StateSpace::gain(dmatrix![0.0]).unwrap();
        let r = loop_report(&g, &zero).unwrap();
        assert_eq!((r.sensitivity_bandwidth, r.dc_sensitivity, r.order), (None, 1.0, 0));
        assert!(loop_report(&g, &StateSpace::gain(dmatrix![0.0, 1.0]).unwrap()).is_err());
    }
}
