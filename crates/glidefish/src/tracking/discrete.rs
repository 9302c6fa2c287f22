//! A continuous controller K(s) = (A, B, C, D) run at the controller period T: its
//! zero-order-hold discretisation (the error e is held over each period, as the flight
//! computer's samples are):
//!
//! x_{k+1} = A_d x_k + B_d e_k,  u_k = C x_k + D e_k,  A_d = e^{AT},  B_d = ∫₀ᵀ e^{As} ds B,
//!
//! both from one exponential of the block matrix [[A, B], [0, 0]]·T (Van Loan), by
//! `lti::expm`. ZOH rather than Tustin: it is exact for a held input, keeps A_d's eigenvalues
//! at e^{λT} (stable stays stable, however fast the weight's poles at −500 1/s are against
//! T = 0.1 s), and needs no prewarping.

use nalgebra::{DMatrix, DVector};

use crate::lti::{expm, LtiError, StateSpace};

/// K(s) discretised at `period`, with its state.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteController {
    pub ad: DMatrix<f64>,
    pub bd: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d: DMatrix<f64>,
    pub period: f64,
    state: DVector<f64>,
}

impl DiscreteController {
    /// The ZOH discretisation of `k` at `period` (s), state zero.
    pub fn zoh(k: &StateSpace, period: f64) -> Result<Self, LtiError> {
        let (n, m) = (k.states(), k.inputs());
        let mut big = DMatrix::zeros(n + m, n + m);
        big.view_mut((0, 0), (n, n)).copy_from(&(k.a() * period));
        big.view_mut((0, n), (n, m)).copy_from(&(k.b() * period));
        let e = expm(&big)?;
        Ok(DiscreteController {
            ad: e.view((0, 0), (n, n)).into_owned(),
            bd: e.view((0, n), (n, m)).into_owned(),
            c: k.c().clone(),
            d: k.d().clone(),
            period,
            state: DVector::zeros(n),
        })
    }

    /// The output for input `e` at this tick, then the state advanced to the next tick.
    pub fn step(&mut self, e: &[f64]) -> Vec<f64> {
        let e = DVector::from_column_slice(e);
        let u = &self.c * &self.state + &self.d * &e;
        self.state = &self.ad * &self.state + &self.bd * &e;
        u.iter().copied().collect()
    }

    /// The output for input `e` at this tick without advancing.
    pub fn output(&self, e: &[f64]) -> Vec<f64> {
        let e = DVector::from_column_slice(e);
        (&self.c * &self.state + &self.d * &e).iter().copied().collect()
    }

    /// Advance the state by one tick with input `e`.
    pub fn advance(&mut self, e: &[f64]) {
        let e = DVector::from_column_slice(e);
        self.state = &self.ad * &self.state + &self.bd * &e;
    }

    pub fn state(&self) -> &DVector<f64> {
        &self.state
    }

    pub fn reset(&mut self) {
        self.state.fill(0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zoh_of_first_order_lag_is_exact() {
        // K(s) = 2/(s + 3): A_d = e^{−3T}, B_d = (1 − e^{−3T})/3·2
        let k = StateSpace::new(DMatrix::from_element(1, 1, -3.0), DMatrix::from_element(1, 1, 2.0), DMatrix::from_element(1, 1, 1.0), DMatrix::zeros(1, 1)).unwrap();
        let t = 0.1;
        let dk = DiscreteController::zoh(&k, t).unwrap();
        assert!((dk.ad[(0, 0)] - (-3.0 * t).exp()).abs() < 1e-15);
        assert!((dk.bd[(0, 0)] - 2.0 * (1.0 - (-3.0 * t).exp()) / 3.0).abs() < 1e-15);
        // a held unit step: the samples are the continuous step response 2/3(1 − e^{−3t})
        let mut dk = dk;
        let mut y = 0.0;
        for _ in 0..10 {
            y = dk.step(&[1.0])[0];
        }
        let exact = 2.0 / 3.0 * (1.0 - (-3.0 * 0.9f64).exp());
        assert!((y - exact).abs() < 1e-14, "{y} vs {exact}");
    }
}
