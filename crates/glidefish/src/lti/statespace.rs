//! Continuous-time state-space systems ẋ = Ax + Bu, y = Cx + Du.
//!
//! The one system type of the LTI toolkit: interconnections, Gramians, norms, H∞ synthesis
//! and balanced truncation all take and return a [`StateSpace`]. A static gain is a system
//! with zero states (A is 0×0, B is 0×m, C is p×0).

use nalgebra::{Complex, DMatrix};

use super::{check, LtiError};

/// A continuous-time LTI system in state-space form, matrices `nalgebra::DMatrix<f64>`.
///
/// Built with [`StateSpace::new`], which checks shapes and finiteness, so every value of this
/// type is consistent: A is n×n, B n×m, C p×n, D p×m.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
}

impl StateSpace {
    /// The system (A, B, C, D). Errors name the matrix and the shape it should have, or the
    /// first non-finite entry.
    ///
    /// ```
    /// use nalgebra::dmatrix;
    /// use glidefish::lti::StateSpace;
    /// // 1/(s+1)
    /// let g = StateSpace::new(dmatrix![-1.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]).unwrap();
    /// assert_eq!((g.states(), g.inputs(), g.outputs()), (1, 1, 1));
    /// assert!((g.frequency_response(0.0)[(0, 0)].re - 1.0).abs() < 1e-15);
    /// ```
    pub fn new(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>) -> Result<StateSpace, LtiError> {
        let n = a.nrows();
        check::square("A", &a)?;
        let (p, m) = (d.nrows(), d.ncols());
        check::shape("B", &b, n, m, || format!("A is {n}×{n} and D is {p}×{m}, so B must be {n}×{m}"))?;
        check::shape("C", &c, p, n, || format!("A is {n}×{n} and D is {p}×{m}, so C must be {p}×{n}"))?;
        for (name, m) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            check::finite(name, m)?;
        }
        Ok(StateSpace { a, b, c, d })
    }

    /// A static gain y = Du (no states).
    pub fn gain(d: DMatrix<f64>) -> Result<StateSpace, LtiError> {
        let (p, m) = (d.nrows(), d.ncols());
        StateSpace::new(DMatrix::zeros(0, 0), DMatrix::zeros(0, m), DMatrix::zeros(p, 0), d)
    }

    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }
    pub fn c(&self) -> &DMatrix<f64> {
        &self.c
    }
    pub fn d(&self) -> &DMatrix<f64> {
        &self.d
    }
    /// The four matrices, moved out.
    pub fn into_parts(self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        (self.a, self.b, self.c, self.d)
    }

    /// Number of states n.
    pub fn states(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs m.
    pub fn inputs(&self) -> usize {
        self.d.ncols()
    }
    /// Number of outputs p.
    pub fn outputs(&self) -> usize {
        self.d.nrows()
    }

    /// The poles (eigenvalues of A), sorted by real part then imaginary part.
    pub fn poles(&self) -> Result<Vec<Complex<f64>>, LtiError> {
        if self.states() == 0 {
            return Ok(Vec::new());
        }
        super::lyapunov::eigenvalues(&self.a)
    }

    /// Whether every pole lies in the open left half plane (a static gain is stable).
    pub fn is_stable(&self) -> Result<bool, LtiError> {
        Ok(self.poles()?.iter().all(|z| z.re < 0.0))
    }

    /// G(jω) = C (jωI − A)⁻¹ B + D at the angular frequency ω (rad/s), p×m complex.
    /// At a pole on the imaginary axis the solve fails and the entries are non-finite.
    pub fn frequency_response(&self, omega: f64) -> DMatrix<Complex<f64>> {
        self.evaluate(Complex::new(0.0, omega))
    }

    /// G(s) = C (sI − A)⁻¹ B + D at a complex point s.
    pub fn evaluate(&self, s: Complex<f64>) -> DMatrix<Complex<f64>> {
        let n = self.states();
        let d = self.d.map(|x| Complex::new(x, 0.0));
        if n == 0 {
            return d;
        }
        let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
            let a = Complex::new(-self.a[(i, j)], 0.0);
            if i == j {
                a + s
            } else {
                a
            }
        });
        let b = self.b.map(|x| Complex::new(x, 0.0));
        let c = self.c.map(|x| Complex::new(x, 0.0));
        match m.lu().solve(&b) {
            Some(x) => c * x + d,
            None => DMatrix::from_element(self.outputs(), self.inputs(), Complex::new(f64::NAN, f64::NAN)),
        }
    }

    /// The DC gain −CA⁻¹B + D, or `None` when A is singular (a pole at s = 0).
    pub fn dc_gain(&self) -> Option<DMatrix<f64>> {
        if self.states() == 0 {
            return Some(self.d.clone());
        }
        let x = self.a.clone().lu().solve(&self.b)?;
        let g = &self.d - &self.c * x;
        g.iter().all(|v| v.is_finite()).then_some(g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn shapes_are_checked_and_named() {
        let e = StateSpace::new(dmatrix![-1.0, 0.0; 0.0, -2.0], dmatrix![1.0], dmatrix![1.0, 0.0], dmatrix![0.0]).unwrap_err();
        assert!(e.to_string().starts_with("B is 1×1 but A is 2×2"), "{e}");
        let e = StateSpace::new(dmatrix![-1.0], dmatrix![1.0], dmatrix![f64::NAN], dmatrix![0.0]).unwrap_err();
        assert!(matches!(e, LtiError::NonFinite { name: "C", .. }), "{e}");
    }

    #[test]
    fn frequency_response_of_a_second_order_system() {
        // 1/(s² + 2ζω s + ω²) with ω = 2, ζ = 0.1, evaluated at resonance: 1/(j·2ζω²)
        let (w, z) = (2.0, 0.1);
        let g = StateSpace::new(dmatrix![0.0, 1.0; -w * w, -2.0 * z * w], dmatrix![0.0; 1.0], dmatrix![1.0, 0.0], dmatrix![0.0]).unwrap();
        let h = g.frequency_response(w)[(0, 0)];
        let exact = Complex::new(0.0, -1.0 / (2.0 * z * w * w));
        assert!((h - exact).norm() < 1e-14, "{h}");
        assert!((g.dc_gain().unwrap()[(0, 0)] - 0.25).abs() < 1e-15);
        assert!(g.is_stable().unwrap());
    }

    #[test]
    fn a_static_gain_has_no_states() {
        let k = StateSpace::gain(dmatrix![1.0, 2.0]).unwrap();
        assert_eq!((k.states(), k.inputs(), k.outputs()), (0, 2, 1));
        assert_eq!(k.frequency_response(3.0)[(0, 1)], Complex::new(2.0, 0.0));
        assert!(k.is_stable().unwrap());
    }
}
