//! The generalised plant, partitioned, and its normalisation D₁₂ → [0; I], D₂₁ → [0 I].
//!
//! With z̃ = Θ_z z (Θ_z orthogonal), w = Θ_w w̃ (Θ_w orthogonal), u = T_u ũ and ỹ = T_y y
//! (T_u, T_y invertible), the plant keeps its H∞ problem (‖T_z̃w̃‖∞ = ‖T_zw‖∞) and
//! D̃₁₂ = Θ_z D₁₂ T_u = [0; I], D̃₂₁ = T_y D₂₁ Θ_w = [0 I] (the scalings of SLICOT's SB10PD;
//! Zhou–Doyle–Glover §17.2). A controller K̃ of the normalised plant is one of the
//! original plant as K = T_u K̃ T_y. Θ_z's last m₂ rows span range(D₁₂) (from the SVD of
//! D₁₂ padded to a square), T_u = (U_rᵀD₁₂)⁻¹; likewise for D₂₁ from the SVD of D₂₁ᵀ.

use nalgebra::DMatrix;

use super::super::structure::SVD_MAX_ITERATIONS;
use super::super::LtiError;

/// A generalised plant split as python-control does: the last `p2` outputs are the
/// measurements y, the last `m2` inputs the controls u.
#[derive(Debug, Clone)]
pub(crate) struct Plant {
    pub a: DMatrix<f64>,
    pub b1: DMatrix<f64>,
    pub b2: DMatrix<f64>,
    pub c1: DMatrix<f64>,
    pub c2: DMatrix<f64>,
    pub d11: DMatrix<f64>,
    pub d12: DMatrix<f64>,
    pub d21: DMatrix<f64>,
    pub d22: DMatrix<f64>,
}

impl Plant {
    pub fn split(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>, d: &DMatrix<f64>, p2: usize, m2: usize) -> Plant {
        let n = a.nrows();
        let (p, m) = (d.nrows(), d.ncols());
        let (p1, m1) = (p - p2, m - m2);
        Plant {
            a: a.clone(),
            b1: b.view((0, 0), (n, m1)).into_owned(),
            b2: b.view((0, m1), (n, m2)).into_owned(),
            c1: c.view((0, 0), (p1, n)).into_owned(),
            c2: c.view((p1, 0), (p2, n)).into_owned(),
            d11: d.view((0, 0), (p1, m1)).into_owned(),
            d12: d.view((0, m1), (p1, m2)).into_owned(),
            d21: d.view((p1, 0), (p2, m1)).into_owned(),
            d22: d.view((p1, m1), (p2, m2)).into_owned(),
        }
    }
    pub fn n(&self) -> usize {
        self.a.nrows()
    }
    pub fn m1(&self) -> usize {
        self.b1.ncols()
    }
    pub fn m2(&self) -> usize {
        self.b2.ncols()
    }
    pub fn p1(&self) -> usize {
        self.c1.nrows()
    }
    pub fn p2(&self) -> usize {
        self.c2.nrows()
    }
}

/// The normalised plant and the input/output transformations that undo it on a controller.
#[derive(Debug, Clone)]
pub(crate) struct Normalised {
    pub plant: Plant,
    /// u = T_u ũ (m₂×m₂).
    pub t_u: DMatrix<f64>,
    /// ỹ = T_y y (p₂×p₂).
    pub t_y: DMatrix<f64>,
}

/// Singular values of `m` (sorted descending) and, for a tall `m` (rows ≥ cols), a full
/// orthogonal matrix whose last `cols` columns span range(m) and whose first `rows − cols`
/// span its orthogonal complement (valid when m has full column rank).
pub(crate) fn range_basis(m: &DMatrix<f64>) -> Result<(Vec<f64>, DMatrix<f64>), LtiError> {
    let (r, c) = (m.nrows(), m.ncols());
    debug_assert!(r >= c);
    let mut square = DMatrix::<f64>::zeros(r, r);
    square.view_mut((0, 0), (r, c)).copy_from(m);
    let svd = nalgebra::linalg::SVD::try_new(square, true, false, f64::EPSILON, SVD_MAX_ITERATIONS).ok_or(LtiError::NotConverged {
        what: "singular value decomposition of D12/D21",
        iterations: SVD_MAX_ITERATIONS,
        measure: "iterations",
        residual: f64::NAN,
        tolerance: f64::EPSILON,
    })?;
    let u = svd.u.expect("requested");
    let mut order: Vec<usize> = (0..r).collect();
    order.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let sv: Vec<f64> = order.iter().take(c).map(|&i| svd.singular_values[i]).collect();
    // complement first (the smallest r − c), then the range (the largest c, in order)
    let mut basis = DMatrix::<f64>::zeros(r, r);
    for (k, &i) in order[c..].iter().chain(order[..c].iter()).enumerate() {
        basis.set_column(k, &u.column(i));
    }
    Ok((sv, basis))
}

/// Normalises D₁₂ and D₂₁ (which must have full column / row rank: checked before).
pub(crate) fn normalise(p: &Plant) -> Result<Normalised, LtiError> {
    let (p1, m1, m2, p2) = (p.p1(), p.m1(), p.m2(), p.p2());
    // D12: Θ_z = basisᵀ, R12 = (last m2 rows of Θ_z) D12, T_u = R12⁻¹
    let (_, bz) = range_basis(&p.d12)?;
    let theta_z = bz.transpose();
    let r12 = theta_z.view((p1 - m2, 0), (m2, p1)) * &p.d12;
    let t_u = invert(r12, "D12")?;
    // D21: with the basis of range(D21ᵀ), Θ_w = basis, R21 = D21 (last p2 columns of Θ_w)
    let (_, bw) = range_basis(&p.d21.transpose())?;
    let theta_w = bw;
    let r21 = &p.d21 * theta_w.view((0, m1 - p2), (m1, p2));
    let t_y = invert(r21, "D21")?;

    let mut d12 = DMatrix::<f64>::zeros(p1, m2);
    d12.view_mut((p1 - m2, 0), (m2, m2)).fill_with_identity();
    let mut d21 = DMatrix::<f64>::zeros(p2, m1);
    d21.view_mut((0, m1 - p2), (p2, p2)).fill_with_identity();
    let plant = Plant {
        a: p.a.clone(),
        b1: &p.b1 * &theta_w,
        b2: &p.b2 * &t_u,
        c1: &theta_z * &p.c1,
        c2: &t_y * &p.c2,
        d11: &theta_z * &p.d11 * &theta_w,
        d12,
        d21,
        d22: &t_y * &p.d22 * &t_u,
    };
    Ok(Normalised { plant, t_u, t_y })
}

fn invert(m: DMatrix<f64>, name: &'static str) -> Result<DMatrix<f64>, LtiError> {
    m.try_inverse().filter(|x| x.iter().all(|v| v.is_finite())).ok_or_else(|| LtiError::NotConverged {
        what: if name == "D12" { "inversion of the D12 scaling" } else { "inversion of the D21 scaling" },
        iterations: 1,
        measure: "singular scaling matrix",
        residual: f64::NAN,
        tolerance: f64::EPSILON,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn d12_and_d21_become_identity_blocks() {
        let a = dmatrix![-1.0, 0.5; 0.0, -2.0];
        let b = dmatrix![1.0, 0.0, 2.0; 0.0, 1.0, 1.0];
        let c = dmatrix![1.0, 0.0; 0.0, 1.0; 1.0, 1.0];
        let d = dmatrix![0.1, 0.2, 3.0; 0.0, 0.1, 4.0; 2.0, -1.0, 0.5];
        let p = Plant::split(&a, &b, &c, &d, 1, 1);
        let nz = normalise(&p).unwrap();
        assert!((&nz.plant.d12 - dmatrix![0.0; 1.0]).norm() < 1e-15);
        assert!((&nz.plant.d21 - dmatrix![0.0, 1.0]).norm() < 1e-15);
        // the defining identities hold with the unrounded transformations
        let (_, bz) = range_basis(&p.d12).unwrap();
        let d12t = bz.transpose() * &p.d12 * &nz.t_u;
        assert!((d12t - dmatrix![0.0; 1.0]).norm() < 1e-14);
        let (_, bw) = range_basis(&p.d21.transpose()).unwrap();
        let d21t = &nz.t_y * &p.d21 * bw;
        assert!((d21t - dmatrix![0.0, 1.0]).norm() < 1e-14);
    }
}
