//! Figs 5.5–5.6 and 8.1–8.3: steady spirals against one control (`sweep spiral`), with the
//! end points and monotony of each curve for the caption.

use super::args::Values;
use super::{Figure, FigureData, FigureError, Resolution};
use crate::equilibrium::record::SpiralRecord;
use crate::units::round6;
use crate::equilibrium::sweep::{spiral_grid, SweepPoint};
use crate::equilibrium::NewtonOptions;
use crate::units::Dimension;
use crate::vehicle::builtin;

/// A sweep figure's command and caption.
#[derive(Debug, Clone, PartialEq)]
pub struct Recipe {
    pub vehicle: &'static str,
    pub m0: Values,
    pub rp1: Values,
    pub tail: Values,
    /// The plot's horizontal axis: `tail_deg`, `m0_kg` or `r_p1_m`.
    pub x: &'static str,
    /// The plotted outputs: `R_m`, or `curvature_per_m`, `torsion_per_m`, `V_m_s`.
    pub ys: &'static [&'static str],
    what: &'static str,
    note: &'static str,
}

const KAPPA_TAU_V: &[&str] = &["curvature_per_m", "torsion_per_m", "V_m_s"];

impl Recipe {
    /// The recipe of figure `id` at `res`.
    pub fn of(id: &str, res: Resolution) -> Self {
        use Values::One;
        match id {
            "5.5" => Recipe {
                vehicle: "miniature-glider",
                m0: One("30g"),
                rp1: One("0.5cm"),
                tail: Values::range("30deg", "60deg", res.pick(4, 13, 61)),
                x: "tail_deg",
                ys: &["R_m"],
                what: "Turning radius against the tail angle δ (m0 = 30 g, r_p1 = 0.5 cm)",
                note: "range δ = 30°–60° as Table 5.2; R_m is the physical radius, the CSV also holds R_dissertation_m (without v2, as Table 5.2)",
            },
            "5.6" => Recipe {
                vehicle: "miniature-glider",
                m0: Values::range("10g", "50g", res.pick(5, 17, 81)),
                rp1: One("0.5cm"),
                tail: One("45deg"),
                x: "m0_kg",
                ys: &["R_m"],
                what: "Turning radius against the excess mass m0 (r_p1 = 0.5 cm, δ = 45°)",
                note: "the caption of Fig. 5.6 is lost in the OCR: r_p1 = 0.5 cm and δ = 45° (as Table 5.2's m0 rows) and m0 = 10–50 g are chosen",
            },
            "8.1" => Recipe {
                vehicle: "grace",
                m0: One("30g"),
                rp1: One("0.6cm"),
                tail: Values::range("5deg", "60deg", res.pick(4, 12, 56)),
                x: "tail_deg",
                ys: KAPPA_TAU_V,
                what: "Curvature κ, torsion τ and speed V of Grace's steady spiral against the tail angle δ (m0 = 30 g, r_p1 = 0.6 cm)",
                note: "§8.2 fixes m0 and r_p1 at \"30 g and 6 cm\" (OCR); 6 cm is outside Grace's ±2 cm rail, read as 0.6 cm; δ = 5°–60° chosen",
            },
            "8.2" => Recipe {
                vehicle: "grace",
                m0: Values::range("10g", "100g", res.pick(4, 19, 91)),
                rp1: One("0.6cm"),
                tail: One("45deg"),
                x: "m0_kg",
                ys: KAPPA_TAU_V,
                what: "Curvature κ, torsion τ and speed V of Grace's steady spiral against the excess mass m0 (r_p1 = 0.6 cm, δ = 45°)",
                note: "the fixed controls of Figs 8.2–8.3 are not legible: r_p1 = 0.6 cm (as Fig. 8.1), δ = 45° and m0 = 10–100 g are chosen",
            },
            _ => Recipe {
                vehicle: "grace",
                m0: One("30g"),
                rp1: Values::range("0.2cm", "1.9cm", res.pick(4, 18, 86)),
                tail: One("45deg"),
                x: "r_p1_m",
                ys: KAPPA_TAU_V,
                what: "Curvature κ, torsion τ and speed V of Grace's steady spiral against the movable-mass position r_p1 (m0 = 30 g, δ = 45°)",
                note: "the fixed controls of Figs 8.2–8.3 are not legible: m0 = 30 g (as Fig. 8.1), δ = 45° and r_p1 = 0.2–1.9 cm (inside Grace's rail, assumed ±2 cm) are chosen",
            },
        }
    }

    /// The command line (without `glidefish`) writing `csv` and `svg`.
    pub fn argv(&self, csv: &str, svg: &str) -> Vec<String> {
        let (m0, rp1, tail, ys) = (self.m0.text(), self.rp1.text(), self.tail.text(), self.ys.join(","));
        ["sweep", "spiral", "--vehicle", self.vehicle, "--m0", &m0, "--rp1", &rp1, "--tail", &tail, "--format", "csv", "--out", csv, "--plot", svg, "--x", self.x, "--y", &ys].map(String::from).to_vec()
    }
}

/// A sweep figure: the swept axes (SI, as `sweep spiral` keys them) and the solved points.
#[derive(Debug, Clone)]
pub struct SweepFigure {
    pub vehicle: String,
    /// `m0_kg`, `r_p1_m`, `tail_deg` with their values (SI).
    pub axes: [(&'static str, Vec<f64>); 3],
    pub points: Vec<SweepPoint<SpiralRecord>>,
    /// The plot's horizontal axis and outputs.
    pub x: &'static str,
    pub ys: &'static [&'static str],
}

/// The value of a record's key as `sweep spiral` names it.
pub fn value(r: &SpiralRecord, key: &str) -> f64 {
    match key {
        "m0_kg" => r.m0_kg,
        "r_p1_m" => r.r_p1_m,
        "tail_deg" => r.tail_deg,
        "R_m" => r.radius_m,
        "curvature_per_m" => r.curvature_per_m,
        "torsion_per_m" => r.torsion_per_m,
        "V_m_s" => r.speed_m_s,
        _ => f64::NAN,
    }
}

/// Fig. 5.5, 5.6, 8.1, 8.2 or 8.3, solved with the default Newton options; a point that
/// cannot be solved fails the figure.
pub fn compute(id: &str, res: Resolution) -> Result<Figure, FigureError> {
    let r = Recipe::of(id, res);
    let vehicle = builtin::load(r.vehicle)?;
    let axes = [("m0_kg", r.m0.values(Dimension::MASS)?), ("r_p1_m", r.rp1.values(Dimension::LENGTH)?), ("tail_deg", r.tail.values(Dimension::ANGLE)?)];
    let points = spiral_grid(&vehicle, &axes[0].1, &axes[1].1, &axes[2].1, &NewtonOptions::default())?;
    let failures = points.iter().filter(|p| p.outcome.is_err()).count();
    if failures > 0 {
        return Err(FigureError::SweepPoints { failures, points: points.len() });
    }
    let recs: Vec<&SpiralRecord> = points.iter().filter_map(|p| p.outcome.as_ref().ok()).collect();
    let xs: Vec<f64> = recs.iter().map(|rec| value(rec, r.x)).collect();
    let (x_unit, x_scale, x_sym) = match r.x {
        "tail_deg" => ("°", 1.0, "δ"),
        "m0_kg" => (" g", 1000.0, "m0"),
        _ => (" cm", 100.0, "r_p1"),
    };
    let (i0, i1) = (0, xs.len() - 1);
    let mut parts = Vec::new();
    for y in r.ys {
        let v: Vec<f64> = recs.iter().map(|rec| value(rec, y)).collect();
        let (sym, unit) = match *y {
            "R_m" => ("R", "m"),
            "curvature_per_m" => ("κ", "1/m"),
            "torsion_per_m" => ("τ", "1/m"),
            _ => ("V", "m/s"),
        };
        let mono = if v.windows(2).all(|w| w[1] < w[0]) {
            "falling throughout"
        } else if v.windows(2).all(|w| w[1] > w[0]) {
            "rising throughout"
        } else {
            "not monotonic"
        };
        parts.push(format!("{sym} from {:.3} {unit} to {:.3} {unit} ({mono})", v[i0], v[i1]));
    }
    let caption = format!("{}: as {x_sym} goes from {}{x_unit} to {}{x_unit}, {}.", r.what, round6(xs[i0] * x_scale), round6(xs[i1] * x_scale), parts.join("; "));
    let fig = SweepFigure { vehicle: vehicle.name.clone(), axes, points, x: r.x, ys: r.ys };
    Ok(Figure { data: FigureData::Sweep(fig), caption, notes: vec![r.note.to_string()] })
}
