//! What a continuation returns: the branch points with their stability, the special points
//! located on it, how it ended, and what it cost.

use nalgebra::Complex;

use super::family::Parameter;
use crate::stability::Stability;

/// One point of a traced branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// Scaled arclength from the start (the parameter counts in units of the parameter scale).
    pub arclength: f64,
    /// Parameter value (SI).
    pub parameter: f64,
    /// The unknowns of the family (spiral: θ, φ, ω3, V, α, β; glide: θ, V, α; SI).
    pub x: Vec<f64>,
    /// Parameter component of the unit tangent (changes sign at a fold).
    pub tangent_parameter: f64,
    /// Eigenvalues of the 8-state linearisation and the Hurwitz verdict.
    pub stability: Stability,
    /// Eigenvalues with positive real part.
    pub unstable_eigenvalues: usize,
    /// Corrector iterations that gave this point (0 for the start when it needed none).
    pub corrector_iterations: usize,
    /// ‖F‖∞ at the point (the steady-state equations' residual, m/s² and rad/s²).
    pub residual: f64,
}

/// The kind of a special point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "snake_case"))]
pub enum SpecialKind {
    /// A fold (limit point): the parameter turns; the steady-state Jacobian F_x is singular.
    Fold,
    /// A Hopf point: a complex pair of the 8-state linearisation crosses the imaginary axis.
    Hopf,
    /// A branch point: another branch of steady motions crosses this one (the bordered
    /// Jacobian's determinant changes sign; the parameter does not turn).
    BranchPoint,
    /// A real eigenvalue crosses zero with neither a fold nor a branch point detected (a
    /// degenerate point: reported, not classified further).
    RealCrossing,
}

impl SpecialKind {
    /// The usual short label (AUTO, MatCont): LP, H, BP, ZC.
    pub fn label(self) -> &'static str {
        match self {
            SpecialKind::Fold => "LP",
            SpecialKind::Hopf => "H",
            SpecialKind::BranchPoint => "BP",
            SpecialKind::RealCrossing => "ZC",
        }
    }
}

impl std::fmt::Display for SpecialKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SpecialKind::Fold => "fold",
            SpecialKind::Hopf => "Hopf point",
            SpecialKind::BranchPoint => "branch point",
            SpecialKind::RealCrossing => "real eigenvalue crossing",
        })
    }
}

/// The independent check of a located special point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpecialCheck {
    /// At a fold: the eigenvalue of the steady-state Jacobian F_x of smallest modulus, and
    /// that modulus over the largest one (zero at an exact fold).
    Fold { smallest_eigenvalue: Complex<f64>, relative: f64 },
    /// At a Hopf point: the critical pair's real part (1/s, zero at an exact Hopf point) and
    /// its imaginary part, the angular frequency of the oscillation born there (rad/s).
    Hopf { real_part: f64, frequency: f64 },
    /// At a branch point or real crossing: the 8-state eigenvalue nearest zero (1/s).
    ZeroEigenvalue { eigenvalue: f64 },
}

/// A special point located on a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecialPoint {
    pub kind: SpecialKind,
    /// It lies between branch points `after` and `after + 1`.
    pub after: usize,
    pub arclength: f64,
    /// Parameter value (SI), located to the tolerance of [`super::ContinuationOptions::locate_tolerance`].
    pub parameter: f64,
    pub x: Vec<f64>,
    /// Stability at the point itself (the critical eigenvalues are on the axis).
    pub stability: Stability,
    pub check: SpecialCheck,
    /// Iterations of the locating secant/bisection.
    pub locate_iterations: usize,
}

/// Why a branch ended.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(tag = "reason", rename_all = "snake_case"))]
pub enum BranchEnd {
    /// The parameter reached one end of the requested interval (the last point lies exactly on it).
    ParameterBound { value: f64 },
    /// The branch came back to its start: a closed curve of steady motions.
    ClosedLoop,
    /// The point limit was reached.
    MaxPoints { points: usize },
    /// The corrector failed even at the smallest step.
    StepTooSmall { parameter: f64, step: f64, why: String },
    /// The branch left the model's physical region.
    Inadmissible { parameter: f64, why: String },
}

impl BranchEnd {
    /// The branch was traced to where it was asked to go (or closed on itself).
    pub fn is_complete(&self) -> bool {
        matches!(self, BranchEnd::ParameterBound { .. } | BranchEnd::ClosedLoop)
    }
}

impl std::fmt::Display for BranchEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BranchEnd::ParameterBound { .. } => f.write_str("reached the end of the parameter interval"),
            BranchEnd::ClosedLoop => f.write_str("closed on itself"),
            BranchEnd::MaxPoints { points } => write!(f, "stopped at the limit of {points} points"),
            BranchEnd::StepTooSmall { step, why, .. } => write!(f, "stopped: the corrector failed at the smallest step {step:.1e} ({why})"),
            BranchEnd::Inadmissible { why, .. } => write!(f, "stopped: {why}"),
        }
    }
}

/// What tracing cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BranchStats {
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub corrector_iterations: usize,
    /// Eigenvalue computations of the 8-state linearisation.
    pub eigen_evaluations: usize,
}

/// A traced branch of steady motions.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    pub parameter: Parameter,
    /// The parameter's scale in the arclength (SI): arclength counts the parameter in units of it.
    pub parameter_scale: f64,
    pub points: Vec<BranchPoint>,
    pub special: Vec<SpecialPoint>,
    /// How the branch ended in its direction of travel (the increasing side, for a branch
    /// traced both ways).
    pub end: BranchEnd,
    /// For a branch traced both ways: how its decreasing side ended (its first point).
    pub start_end: Option<BranchEnd>,
    pub stats: BranchStats,
}

/// A piece of a branch of one stability, for plotting: (parameter, x) vertices; the pieces
/// meet at the special points where the stability changes.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    pub stable: bool,
    pub vertices: Vec<(f64, Vec<f64>)>,
}

impl Branch {
    /// The branch cut where the stability changes, each piece ending on the special point
    /// (or midway, if none was located) between its last point and the next piece's first.
    pub fn segments(&self) -> Vec<Segment> {
        let mut out: Vec<Segment> = Vec::new();
        for (i, p) in self.points.iter().enumerate() {
            let v = (p.parameter, p.x.clone());
            match out.last_mut() {
                Some(s) if s.stable == p.stability.stable => s.vertices.push(v),
                Some(s) => {
                    // the junction: the special point in this interval, else the midpoint
                    let join = self
                        .special
                        .iter()
                        .find(|q| q.after + 1 == i && matches!(q.kind, SpecialKind::Hopf | SpecialKind::Fold | SpecialKind::RealCrossing | SpecialKind::BranchPoint))
                        .map(|q| (q.parameter, q.x.clone()))
                        .unwrap_or_else(|| {
                            let a = &self.points[i - 1];
                            (0.5 * (a.parameter + p.parameter), a.x.iter().zip(&p.x).map(|(u, w)| 0.5 * (u + w)).collect())
                        });
                    s.vertices.push(join.clone());
                    out.push(Segment { stable: p.stability.stable, vertices: vec![join, v] });
                }
                None => out.push(Segment { stable: p.stability.stable, vertices: vec![v] }),
            }
        }
        out
    }

    /// The parameter interval the branch covers (SI).
    pub fn parameter_range(&self) -> (f64, f64) {
        self.points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.parameter), hi.max(p.parameter)))
    }

    /// Every point of the branch at parameter value `p` (SI): each crossing of p between two
    /// consecutive branch points, linearly interpolated in the scaled arclength (a start for
    /// a Newton polish, not a solution). Coexisting steady motions at one set of controls
    /// are the several crossings.
    pub fn crossings(&self, p: f64) -> Vec<(usize, Vec<f64>)> {
        let mut out = Vec::new();
        for (i, w) in self.points.windows(2).enumerate() {
            let (a, b) = (&w[0], &w[1]);
            if (a.parameter - p) * (b.parameter - p) <= 0.0 && a.parameter != b.parameter {
                // skip the duplicate when p is exactly a branch point shared by two intervals
                if b.parameter == p && i + 2 < self.points.len() {
                    continue;
                }
                let s = (p - a.parameter) / (b.parameter - a.parameter);
                out.push((i, a.x.iter().zip(&b.x).map(|(u, w)| u + s * (w - u)).collect()));
            }
        }
        out
    }
}
