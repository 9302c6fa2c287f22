//! The spiral linearisation as a plant, (8.39)–(8.42).
//!
//! Around a steady spiral the reduced dynamics ṡ = f(s, u) of
//! [`crate::stability::attitude_velocity_field`] (states s = (φ, θ, v1, v2, v3, ω1, ω2, ω3),
//! position and heading dropped because they are cyclic) are linearised by forward-mode AD:
//! A = ∂f/∂s (8×8), B = ∂f/∂u (8×3) at the spiral (8.39)–(8.40). The inputs are in the
//! dissertation's order **u = (r_p1, m0, δ)** of (8.1), in SI: metres, kilograms, radians
//! (so a column of B is the response to 1 m of r_p1, 1 kg of m0, 1 rad of tail angle).
//! The outputs are (φ, θ, v1) by default, C = [I₃ 0₃ₓ₅] (8.41), D = 0 (8.42), or any list
//! of [`Output`]s; an output that is not a state (V, α, β) is linearised by AD too.
//!
//! The dissertation linearises in the transformed states x̃ = (φ, θ, V, α, β, ω1, ω2, ω3),
//! with v = R_bv(α, β)(V, 0, 0)ᵀ (3.6), "for the convenience of computation". Both
//! coordinate choices are offered ([`Coordinates`]): at an equilibrium the two A are similar
//! (Ã = T⁻¹AT with T = ∂s/∂x̃), B̃ = T⁻¹B, C̃ = CT, so the transfer function
//! C(sI − A)⁻¹B is the same; the tests check it by computing both by AD independently.

use nalgebra::{DMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

use crate::dynamics::{Controls, Model};
use crate::equilibrium::spiral::Spiral;
use crate::lti::{LtiError, StateSpace};
use crate::scalar::{c, Scalar};
use crate::stability::{attitude_velocity_field, STATE_NAMES};

/// Names of the plant inputs, in order: u = (r_p1, m0, δ) of (8.1).
pub const INPUT_NAMES: [&str; 3] = ["r_p1", "m0", "tail"];
/// Units of the plant inputs (SI), in the order of [`INPUT_NAMES`].
pub const INPUT_UNITS: [&str; 3] = ["m", "kg", "rad"];
/// Names of the states in the dissertation's transformed coordinates ([`Coordinates::SpeedAngles`]).
pub const SPEED_ANGLE_STATE_NAMES: [&str; 8] = ["phi", "theta", "V", "alpha", "beta", "w1", "w2", "w3"];

/// The plant inputs (r_p1, m0, δ) as the model's controls.
pub fn controls_from_inputs<T: Copy>(u: &[T; 3]) -> Controls<T> {
    Controls { r_p1: u[0], m0: u[1], tail: u[2] }
}

/// The model's controls as plant inputs (r_p1, m0, δ).
pub fn inputs_from_controls(u: &Controls) -> [f64; 3] {
    [u.r_p1, u.m0, u.tail]
}

/// An output of the spiral plant: a state or a function of the states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Output {
    /// Roll φ (rad).
    Phi,
    /// Pitch θ (rad).
    Theta,
    /// Body velocities v1, v2, v3 (m/s).
    V1,
    V2,
    V3,
    /// Body angular velocities ω1, ω2, ω3 (rad/s).
    W1,
    W2,
    W3,
    /// Speed V = |v| (m/s), nonlinear in the states.
    Speed,
    /// Angle of attack α = atan2(v3, v1) (rad), nonlinear.
    Alpha,
    /// Sideslip β = asin(v2/V) (rad), nonlinear.
    Beta,
}

/// The dissertation's outputs (φ, θ, v1) (8.41).
pub const DEFAULT_OUTPUTS: [Output; 3] = [Output::Phi, Output::Theta, Output::V1];

impl Output {
    /// Every output, in the order of [`Output::name`]'s list.
    pub const ALL: [Output; 11] = [
        Output::Phi,
        Output::Theta,
        Output::V1,
        Output::V2,
        Output::V3,
        Output::W1,
        Output::W2,
        Output::W3,
        Output::Speed,
        Output::Alpha,
        Output::Beta,
    ];

    /// The name on the command line and in files: phi, theta, v1, v2, v3, w1, w2, w3, V, alpha, beta.
    pub fn name(self) -> &'static str {
        match self {
            Output::Phi => "phi",
            Output::Theta => "theta",
            Output::V1 => "v1",
            Output::V2 => "v2",
            Output::V3 => "v3",
            Output::W1 => "w1",
            Output::W2 => "w2",
            Output::W3 => "w3",
            Output::Speed => "V",
            Output::Alpha => "alpha",
            Output::Beta => "beta",
        }
    }

    /// The SI unit: rad, m/s or rad/s.
    pub fn unit(self) -> &'static str {
        match self {
            Output::Phi | Output::Theta | Output::Alpha | Output::Beta => "rad",
            Output::V1 | Output::V2 | Output::V3 | Output::Speed => "m/s",
            Output::W1 | Output::W2 | Output::W3 => "rad/s",
        }
    }

    /// Whether the output is a state (linear in s) rather than a function of the states.
    pub fn is_state(self) -> bool {
        !matches!(self, Output::Speed | Output::Alpha | Output::Beta)
    }

    /// The output by its name ([`Output::name`]).
    pub fn parse(name: &str) -> Result<Output, PlantError> {
        Output::ALL
            .iter()
            .copied()
            .find(|o| o.name() == name.trim())
            .ok_or_else(|| PlantError::UnknownOutput { name: name.trim().to_string() })
    }

    /// Its value at the reduced state s = (φ, θ, v1, v2, v3, ω1, ω2, ω3).
    pub fn value<T: Scalar>(self, s: &[T; 8]) -> T {
        match self {
            Output::Phi => s[0],
            Output::Theta => s[1],
            Output::V1 => s[2],
            Output::V2 => s[3],
            Output::V3 => s[4],
            Output::W1 => s[5],
            Output::W2 => s[6],
            Output::W3 => s[7],
            Output::Speed => (s[2] * s[2] + s[3] * s[3] + s[4] * s[4]).sqrt(),
            Output::Alpha => s[4].atan2(s[2]),
            Output::Beta => (s[3] / (s[2] * s[2] + s[3] * s[3] + s[4] * s[4]).sqrt()).asin(),
        }
    }
}

/// The comma-separated list of output names, for messages.
pub fn output_names() -> String {
    Output::ALL.iter().map(|o| o.name()).collect::<Vec<_>>().join(", ")
}

/// The state coordinates of the linearisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Coordinates {
    /// s = (φ, θ, v1, v2, v3, ω1, ω2, ω3), the simulator's states (the default).
    #[default]
    BodyVelocity,
    /// x̃ = (φ, θ, V, α, β, ω1, ω2, ω3), the dissertation's transformed states (§8.3.2).
    SpeedAngles,
}

/// Why the spiral plant could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlantError {
    #[error("unknown output \"{name}\" (allowed: {})", output_names())]
    UnknownOutput { name: String },
    #[error("no outputs chosen (allowed: {})", output_names())]
    NoOutputs,
    #[error("output \"{}\" is listed twice", output.name())]
    DuplicateOutput { output: Output },
    /// The matrices are not finite (a spiral at a singular point of the kinematics, θ = ±90°).
    #[error("the linearisation at the spiral: {0}")]
    Lti(#[from] LtiError),
}

/// The linear plant at a steady spiral, with its operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct SpiralPlant {
    /// (A, B, C, D): 8 states, inputs (r_p1, m0, δ) in SI, the chosen outputs.
    pub system: StateSpace,
    /// The operating spiral.
    pub spiral: Spiral,
    /// The outputs, in the order of the rows of C.
    pub outputs: Vec<Output>,
    /// The coordinates of the states.
    pub coordinates: Coordinates,
    /// The state at the spiral, in those coordinates.
    pub nominal_state: [f64; 8],
    /// The outputs at the spiral (SI).
    pub nominal_outputs: Vec<f64>,
    /// The inputs at the spiral (r_p1 m, m0 kg, δ rad).
    pub nominal_inputs: [f64; 3],
}

impl SpiralPlant {
    /// The state names of [`SpiralPlant::coordinates`].
    pub fn state_names(&self) -> [&'static str; 8] {
        match self.coordinates {
            Coordinates::BodyVelocity => STATE_NAMES,
            Coordinates::SpeedAngles => SPEED_ANGLE_STATE_NAMES,
        }
    }
}

/// The body state s of the transformed state x̃ = (φ, θ, V, α, β, ω): v = R_bv(α, β)(V, 0, 0)ᵀ (3.6).
pub fn body_from_speed_angles<T: Scalar>(x: &[T; 8]) -> [T; 8] {
    let (sa, ca) = x[3].sin_cos();
    let (sb, cb) = x[4].sin_cos();
    let v = x[2];
    [x[0], x[1], v * ca * cb, v * sb, v * sa * cb, x[5], x[6], x[7]]
}

/// The transformed state x̃ = (φ, θ, V, α, β, ω) of a body state s.
pub fn speed_angles_from_body(s: &[f64; 8]) -> [f64; 8] {
    let speed = Output::Speed.value(s);
    [s[0], s[1], speed, Output::Alpha.value(s), Output::Beta.value(s), s[5], s[6], s[7]]
}

/// The dynamics in the transformed states: x̃̇ with V̇ = v·v̇/V, α̇ = (v1 v̇3 − v3 v̇1)/(v1² + v3²),
/// β̇ = (v̇2 − (v2/V) V̇)/√(v1² + v3²) (the time derivatives of (3.6) inverted).
pub fn speed_angle_field<T: Scalar>(model: &Model, x: &[T; 8], u: Controls<T>) -> [T; 8] {
    let s = body_from_speed_angles(x);
    let f = attitude_velocity_field(model, &s, u);
    let (v1, v2, v3) = (s[2], s[3], s[4]);
    let (d1, d2, d3) = (f[2], f[3], f[4]);
    let speed = x[2];
    let vd = (v1 * d1 + v2 * d2 + v3 * d3) / speed;
    let q = v1 * v1 + v3 * v3;
    let ad = (v1 * d3 - v3 * d1) / q;
    let bd = (d2 - v2 / speed * vd) / q.sqrt();
    [f[0], f[1], vd, ad, bd, f[5], f[6], f[7]]
}

fn field_in<T: Scalar>(model: &Model, coords: Coordinates, x: &[T; 8], u: Controls<T>) -> [T; 8] {
    match coords {
        Coordinates::BodyVelocity => attitude_velocity_field(model, x, u),
        Coordinates::SpeedAngles => speed_angle_field(model, x, u),
    }
}

fn outputs_in<T: Scalar>(coords: Coordinates, x: &[T; 8], outputs: &[Output]) -> Vec<T> {
    let s = match coords {
        Coordinates::BodyVelocity => *x,
        Coordinates::SpeedAngles => body_from_speed_angles(x),
    };
    outputs.iter().map(|o| o.value(&s)).collect()
}

/// The linear plant (8.39)–(8.42) at a steady spiral of `model`, with the outputs `outputs`
/// (distinct, at least one; [`DEFAULT_OUTPUTS`] for the dissertation's) in the coordinates
/// `coords`. A and B are exact (forward-mode AD of the model), C is exact for the nonlinear
/// outputs too, D = 0.
pub fn spiral_plant(model: &Model, spiral: &Spiral, outputs: &[Output], coords: Coordinates) -> Result<SpiralPlant, PlantError> {
    if outputs.is_empty() {
        return Err(PlantError::NoOutputs);
    }
    for (i, o) in outputs.iter().enumerate() {
        if outputs[..i].contains(o) {
            return Err(PlantError::DuplicateOutput { output: *o });
        }
    }
    let s0 = spiral.reduced_state();
    let x0 = match coords {
        Coordinates::BodyVelocity => s0,
        Coordinates::SpeedAngles => speed_angles_from_body(&s0),
    };
    let u0 = inputs_from_controls(&spiral.controls);
    // (8.39): A = ∂f/∂x at the spiral
    let uc = controls_from_inputs(&[c::<DualSVec64<8>>(u0[0]), c(u0[1]), c(u0[2])]);
    let (_, a) = jacobian(
        |x: SVector<DualSVec64<8>, 8>| {
            let x: [DualSVec64<8>; 8] = x.into();
            SVector::from(field_in(model, coords, &x, uc))
        },
        &SVector::from(x0),
    );
    // (8.40): B = ∂f/∂u at the spiral
    let xc: [DualSVec64<3>; 8] = x0.map(c);
    let (_, b) = jacobian(
        |u: SVector<DualSVec64<3>, 3>| SVector::from(field_in(model, coords, &xc, controls_from_inputs(&[u[0], u[1], u[2]]))),
        &SVector::from(u0),
    );
    // (8.41): C = ∂y/∂x (the identity rows for the state outputs)
    let p = outputs.len();
    let mut cm = DMatrix::zeros(p, 8);
    for (i, o) in outputs.iter().enumerate() {
        let (_, g) = jacobian(
            |x: SVector<DualSVec64<8>, 8>| {
                let x: [DualSVec64<8>; 8] = x.into();
                SVector::from([outputs_in(coords, &x, std::slice::from_ref(o))[0]])
            },
            &SVector::from(x0),
        );
        cm.row_mut(i).copy_from(&g.row(0));
    }
    let system = StateSpace::new(
        DMatrix::from_fn(8, 8, |i, j| a[(i, j)]),
        DMatrix::from_fn(8, 3, |i, j| b[(i, j)]),
        cm,
        DMatrix::zeros(p, 3), // (8.42)
    )?;
    Ok(SpiralPlant {
        system,
        spiral: spiral.clone(),
        outputs: outputs.to_vec(),
        coordinates: coords,
        nominal_state: x0,
        nominal_outputs: outputs_in(coords, &x0, outputs),
        nominal_inputs: u0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equilibrium::newton::NewtonOptions;
    use crate::equilibrium::spiral;
    use nalgebra::Complex;

    fn grace_spiral() -> (Model, Spiral) {
        let v = crate::vehicle::builtin::load("grace").unwrap();
        let model = Model::new(&v);
        let s = spiral::solve(&model, Controls::new(0.030, 0.006, 45f64.to_radians()), None, &NewtonOptions::default()).unwrap();
        (model, s)
    }

    #[test]
    fn the_default_outputs_are_the_first_three_states() {
        let (model, s) = grace_spiral();
        let p = spiral_plant(&model, &s, &DEFAULT_OUTPUTS, Coordinates::BodyVelocity).unwrap();
        let mut c = DMatrix::zeros(3, 8);
        c.fill_diagonal(1.0);
        assert_eq!(p.system.c(), &c);
        assert_eq!(p.system.d(), &DMatrix::zeros(3, 3));
        assert_eq!(p.nominal_outputs, vec![s.phi, s.theta, s.reduced_state()[2]]);
        assert_eq!(p.nominal_inputs, [0.006, 0.030, 45f64.to_radians()]);
    }

    #[test]
    fn bad_output_lists_are_named() {
        let (model, s) = grace_spiral();
        assert!(matches!(spiral_plant(&model, &s, &[], Coordinates::BodyVelocity), Err(PlantError::NoOutputs)));
        let e = spiral_plant(&model, &s, &[Output::Phi, Output::Phi], Coordinates::BodyVelocity).unwrap_err();
        assert_eq!(e.to_string(), "output \"phi\" is listed twice");
        let e = Output::parse("gamma").unwrap_err();
        assert_eq!(e.to_string(), "unknown output \"gamma\" (allowed: phi, theta, v1, v2, v3, w1, w2, w3, V, alpha, beta)");
        assert_eq!(Output::parse(" V ").unwrap(), Output::Speed);
    }

    #[test]
    fn the_two_coordinate_choices_give_one_transfer_function() {
        let (model, s) = grace_spiral();
        let outs = [Output::Phi, Output::Theta, Output::V1, Output::Speed, Output::Beta];
        let body = spiral_plant(&model, &s, &outs, Coordinates::BodyVelocity).unwrap();
        let tilde = spiral_plant(&model, &s, &outs, Coordinates::SpeedAngles).unwrap();
        // the A matrices differ (a change of coordinates) …
        assert!((body.system.a() - tilde.system.a()).norm() > 1e-3 * body.system.a().norm());
        // … the transfer functions agree
        for w in [0.0, 0.01, 0.1, 0.5, 2.0, 10.0] {
            let (g1, g2) = (body.system.frequency_response(w), tilde.system.frequency_response(w));
            let err = (&g1 - &g2).map(|z: Complex<f64>| z.norm()).max();
            let size = g1.map(|z: Complex<f64>| z.norm()).max();
            assert!(err <= 1e-9 * size, "ω = {w}: |ΔG| = {err:e} of {size:e}");
        }
        assert!((tilde.nominal_outputs[3] - s.speed).abs() < 1e-12);
        assert!((tilde.nominal_outputs[4] - s.beta).abs() < 1e-12);
    }

    #[test]
    fn the_poles_are_the_spiral_stability_eigenvalues() {
        let (model, s) = grace_spiral();
        let p = spiral_plant(&model, &s, &DEFAULT_OUTPUTS, Coordinates::BodyVelocity).unwrap();
        let poles = p.system.poles().unwrap();
        let mut ev = s.stability(&model).unwrap().eigenvalues;
        ev.sort_by(|x, y| x.re.partial_cmp(&y.re).unwrap().then(x.im.partial_cmp(&y.im).unwrap()));
        assert_eq!(poles.len(), 8);
        for (a, b) in poles.iter().zip(&ev) {
            assert!((a - b).norm() < 1e-9 * (1.0 + b.norm()), "{a} vs {b}");
        }
    }

    /// The DC gain −CA⁻¹B is the sensitivity of the steady spiral's outputs to the controls:
    /// central differences of the nonlinear spiral solve at u ± h.
    #[test]
    fn the_dc_gain_is_the_steady_spiral_sensitivity() {
        let (model, s) = grace_spiral();
        let outs = [Output::Phi, Output::Theta, Output::V1, Output::Speed, Output::Alpha, Output::W3];
        let p = spiral_plant(&model, &s, &outs, Coordinates::BodyVelocity).unwrap();
        let g = p.system.dc_gain().unwrap();
        let u0 = p.nominal_inputs;
        let opts = NewtonOptions::default();
        let steps = [1e-5, 1e-5, 1e-4]; // m, kg, rad
        for j in 0..3 {
            let mut fd = [Vec::new(), Vec::new()];
            for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
                let mut u = u0;
                u[j] += sign * steps[j];
                let sp = spiral::solve_from(&model, controls_from_inputs(&u), s.state(), &opts, s.start.clone()).unwrap();
                fd[k] = outs.iter().map(|o| o.value(&sp.reduced_state())).collect();
            }
            for i in 0..outs.len() {
                let d = (fd[0][i] - fd[1][i]) / (2.0 * steps[j]);
                let scale = g.column(j).amax();
                assert!((d - g[(i, j)]).abs() < 1e-5 * scale, "∂{}/∂{}: finite differences {d:e}, −CA⁻¹B {:e}", outs[i].name(), INPUT_NAMES[j], g[(i, j)]);
            }
        }
    }
}
