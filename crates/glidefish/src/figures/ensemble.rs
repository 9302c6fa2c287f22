//! Figs 5.1–5.3: the Newton convergence regions (§5.2.2) and the basins of attraction
//! (§5.2.4) of the steady spiral at m0 = 30 g, r_p1 = 0.5 cm, δ = 45°, rows in memory.

use super::args::{quantity, Vary};
use super::{percent, Figure, FigureData, FigureError, Resolution};
use crate::dynamics::{Controls, Model};
use crate::ensemble::basin::{Band, BasinSpec};
use crate::ensemble::basin_map::{self, BasinMap, BasinRow, BasinSummary};
use crate::ensemble::component::{Component, GuessComponent, StartComponent};
use crate::ensemble::region_map::{self, Method, RegionMap, RegionRow};
use crate::ensemble::runner::{MemorySink, Progress};
use crate::ensemble::{Axis, Sampling};
use crate::equilibrium::{spiral, NewtonOptions};
use crate::sim::dopri::DopriOptions;
use crate::units::Dimension;
use crate::vehicle::{builtin, Control};

/// Points per block of the in-memory runs.
const BLOCK: u64 = 2048;

/// The vehicle and controls of Figs 5.1–5.3, as the command line writes them.
const VEHICLE: &str = "miniature-glider";
const M0: &str = "30g";
const RP1: &str = "0.5cm";
const TAIL: &str = "45deg";
/// The basin's time limit (Figs 5.2–5.3).
const MAX_TIME: &str = "200s";

/// An ensemble figure's command: which map, over which components.
#[derive(Debug, Clone, PartialEq)]
pub struct Recipe {
    /// `newton-region` or `basin`.
    pub command: &'static str,
    pub vary: Vec<Vary>,
}

impl Recipe {
    /// The recipe of figure `id` at `res`.
    pub fn of(id: &str, res: Resolution) -> Self {
        match id {
            "5.1b" => Recipe {
                command: "newton-region",
                vary: vec![
                    Vary::new("alpha", "-10deg", "10deg", res.pick(5, 21, 41)),
                    Vary::new("beta", "-10deg", "10deg", res.pick(5, 21, 41)),
                    Vary::new("w3", "-0.9rad/s", "1.1rad/s", res.pick(3, 21, 41)),
                ],
            },
            "5.1a" => Recipe {
                command: "newton-region",
                vary: vec![
                    Vary::new("phi", "-90deg", "90deg", res.pick(19, 37, 73)),
                    Vary::new("theta", "-90deg", "90deg", res.pick(19, 37, 73)),
                    Vary::new("V", "0.05m/s", "0.55m/s", res.pick(3, 11, 21)),
                ],
            },
            "5.3" => {
                let k = res.pick(3, 11, 21);
                Recipe { command: "basin", vary: ["w1", "w2", "w3"].iter().map(|w| Vary::new(w, "-1rad/s", "1rad/s", k)).collect() }
            }
            _ => Recipe {
                command: "basin",
                vary: vec![
                    Vary::new("phi", "-80deg", "80deg", res.pick(5, 21, 41)),
                    Vary::new("theta", "-80deg", "80deg", res.pick(5, 21, 41)),
                    Vary::new("v1", "0.05m/s", "0.5m/s", res.pick(3, 10, 20)),
                ],
            },
        }
    }

    /// The command line (without `glidefish`) writing `csv` and `svg`.
    pub fn argv(&self, csv: &str, svg: &str) -> Vec<String> {
        let mut a: Vec<String> = [self.command, "--vehicle", VEHICLE, "--m0", M0, "--rp1", RP1, "--tail", TAIL].map(String::from).to_vec();
        for v in &self.vary {
            a.push("--vary".into());
            a.push(v.text());
        }
        let extra: &[&str] = if self.command == "basin" { &["--max-time", MAX_TIME] } else { &["--method", "both"] };
        a.extend(extra.iter().map(|s| s.to_string()));
        a.extend(["--out", csv, "--plot", svg, "--fresh", "--quiet"].map(String::from));
        a
    }

    /// The grid axes (SI) of components `C`.
    fn axes<C: Component>(&self) -> Result<Vec<(Axis, C)>, FigureError> {
        let mut out = Vec::new();
        for v in &self.vary {
            let c = C::from_name(v.name)?;
            out.push((Axis { name: c.name().to_string(), values: v.range.values(c.dimension())? }, c));
        }
        Ok(out)
    }
}

/// The vehicle, its model, the controls and the target spiral.
#[derive(Debug, Clone)]
pub struct Setup {
    pub vehicle: crate::Vehicle,
    /// The controls as the command line writes them: m0, r_p1, tail.
    pub controls_text: [&'static str; 3],
    pub controls: Controls,
    pub target: spiral::Spiral,
}

fn setup() -> Result<(Setup, Model), FigureError> {
    let vehicle = builtin::load(VEHICLE)?;
    let (m0, rp1, tail) = (quantity(M0, Dimension::MASS)?, quantity(RP1, Dimension::LENGTH)?, quantity(TAIL, Dimension::ANGLE)?);
    vehicle.check_control(Control::M0, m0)?;
    vehicle.check_control(Control::RP1, rp1)?;
    vehicle.check_control(Control::Tail, tail)?;
    let model = Model::new(&vehicle);
    let controls = Controls::new(m0, rp1, tail);
    let target = spiral::solve(&model, controls, None, &NewtonOptions::default())?;
    Ok((Setup { vehicle, controls_text: [M0, RP1, TAIL], controls, target }, model))
}

/// A Newton convergence map (Fig. 5.1a or 5.1b): its grid and rows.
#[derive(Debug, Clone)]
pub struct RegionFigure {
    pub setup: Setup,
    pub components: Vec<GuessComponent>,
    /// The grid (SI), in the order of `components`.
    pub axes: Vec<Axis>,
    /// Plain, then damped.
    pub methods: Vec<Method>,
    /// The target's (θ, φ, ω3, V, α, β).
    pub target: [f64; 6],
    pub rows: Vec<RegionRow>,
}

/// A basin map (Fig. 5.2 or 5.3): its grid, rows and summary.
#[derive(Debug, Clone)]
pub struct BasinFigure {
    pub setup: Setup,
    pub components: Vec<StartComponent>,
    pub axes: Vec<Axis>,
    /// The initial state of the unvaried components (φ, θ, ψ, v1, v2, v3, ω1, ω2, ω3).
    pub base: [f64; 9],
    pub rows: Vec<BasinRow>,
    pub summary: BasinSummary,
}

fn verdict(o: u8) -> &'static str {
    match o {
        0 => "converges to the target",
        1 => "converges to another physical root",
        2 => "converges to a non-physical root",
        _ => "fails",
    }
}

/// Fig. 5.1a or 5.1b.
pub fn newton_region(id: &str, res: Resolution, progress: &mut dyn Progress) -> Result<Figure, FigureError> {
    let b = id == "5.1b";
    let (setup, model) = setup()?;
    let axes = Recipe::of(id, res).axes::<GuessComponent>()?;
    let target = setup.target.state();
    let map = RegionMap {
        model: &model,
        controls: setup.controls,
        target,
        components: axes.iter().map(|x| x.1).collect(),
        sampling: Sampling::Grid(axes.iter().map(|(ax, _)| ax.clone()).collect()),
        methods: vec![Method::Plain, Method::Damped],
        max_iterations: 50,
    };
    let mut sink = MemorySink::default();
    region_map::run(&map, &mut sink, progress, BLOCK)?;
    let rows = sink.rows;

    let n = rows.len();
    let outcome = |r: &RegionRow, m: usize| r.results[m].1.outcome;
    let hit = |m: usize| rows.iter().filter(|r| outcome(r, m) == 0).count();
    let at: [(GuessComponent, f64); 3] = if b {
        [(GuessComponent::Alpha, 0.0), (GuessComponent::Beta, 0.0), (GuessComponent::W3, 0.1)]
    } else {
        [(GuessComponent::Phi, -10.0), (GuessComponent::Theta, -10.0), (GuessComponent::V, 0.3)]
    };
    let value = |r: &RegionRow, c: GuessComponent| r.guess.0.iter().find(|(k, _)| *k == c).map_or(f64::NAN, |(_, v)| *v);
    let default = match rows.iter().find(|r| at.iter().all(|(c, v)| (value(r, *c) - v).abs() < 1e-6)) {
        Some(r) => format!(
            "from the dissertation's default guess (θ = φ = −10°, ω3 = 0.1 rad/s, V = 0.3 m/s, α = β = 0) plain Newton {} in {} iterations, the trust region {} in {}",
            verdict(r.results[0].1.outcome),
            r.results[0].1.iterations,
            verdict(r.results[1].1.outcome),
            r.results[1].1.iterations
        ),
        None => "the default guess is not on this grid".into(),
    };
    let target_text = match rows.iter().find(|r| outcome(r, 0) == 0) {
        Some(r) => format!(" (θ = {:.4}°, φ = {:.4}°)", r.results[0].1.theta_deg, r.results[0].1.phi_deg),
        None => String::new(),
    };
    let over = if b { "α, β and ω3 (φ = θ = −10°, V = 0.3 m/s)" } else { "φ, θ and V (α = β = 0, ω3 = 0.1 rad/s)" };
    let caption = format!(
        "Newton convergence region over initial guesses of {over} for m0 = 30 g, r_p1 = 0.5 cm, δ = 45°: plain Newton (the dissertation's) reaches the target spiral{target_text} from {:.1} % of the {n} guesses, our trust-region Newton from {:.1} %; {default}. Heat maps: three orthogonal slices through the grid point nearest the target (×), top row plain, bottom row damped; outcome 0 (dark) = the target, 1 another physical root, 2 a non-physical root, 3 failed.",
        percent(hit(0), n),
        percent(hit(1), n)
    );
    let notes = vec![
        if b { "ranges chosen (the axes of Fig. 5.1b are illegible in the OCR): α, β ∈ [−10°, 10°], ω3 ∈ [−0.9, 1.1] rad/s".into() } else { "ranges chosen (the axes of Fig. 5.1a are illegible in the OCR): φ, θ ∈ [−90°, 90°], V ∈ [0.05, 0.55] m/s".into() },
        "§5.2.2 names δ = 30° in the text but the caption and its equilibrium are δ = 45°, used here".into(),
    ];
    let fig = RegionFigure { components: map.components.clone(), axes: axes.into_iter().map(|a| a.0).collect(), methods: map.methods.clone(), target, rows, setup };
    Ok(Figure { data: FigureData::NewtonRegion(fig), caption, notes })
}

/// Fig. 5.2 or 5.3, with the basin's default band (0.5°, 0.005 m/s, 0.01 rad/s), dwell 5 s,
/// checks every 0.1 s and integrator tolerances 1e-6, 1e-9.
pub fn basin(id: &str, res: Resolution, progress: &mut dyn Progress) -> Result<Figure, FigureError> {
    let omega = id == "5.3";
    let (setup, model) = setup()?;
    let axes = Recipe::of(id, res).axes::<StartComponent>()?;
    let spec = BasinSpec {
        model: &model,
        controls: setup.controls,
        target: setup.target.reduced_state(),
        band: Band { angle: quantity("0.5deg", Dimension::ANGLE)?, speed: quantity("0.005m/s", Dimension::SPEED)?, rate: quantity("0.01rad/s", Dimension::ANGULAR_RATE)? },
        dwell: quantity("5s", Dimension::TIME)?,
        max_time: quantity(MAX_TIME, Dimension::TIME)?,
        check_interval: quantity("0.1s", Dimension::TIME)?,
        integrator: DopriOptions { rtol: 1e-6, atol: 1e-9, ..Default::default() },
    };
    let map = BasinMap { spec, components: axes.iter().map(|x| x.1).collect(), sampling: Sampling::Grid(axes.iter().map(|(ax, _)| ax.clone()).collect()) };
    let mut sink = MemorySink::default();
    let summary = basin_map::run(&map, &mut sink, progress, BLOCK)?;
    let rows = sink.rows;

    let n = rows.len();
    let time: Vec<f64> = rows.iter().map(|r| r.time_s).collect();
    let mut times: Vec<f64> = time.iter().copied().filter(|t| t.is_finite()).collect();
    let k = times.len();
    let (lo, hi) = times.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| (a.min(*t), b.max(*t)));
    let med = super::median(&mut times);
    let syms: [&str; 3] = if omega { ["ω1", "ω2", "ω3"] } else { ["φ", "θ", "v1"] };
    // how much the mean convergence time changes along each axis
    let mut spread = Vec::new();
    for (j, sym) in syms.iter().enumerate() {
        let x: Vec<f64> = rows.iter().map(|r| r.start.0[j].1).collect();
        let mut vals = x.clone();
        vals.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        vals.dedup();
        let means: Vec<f64> = vals
            .iter()
            .map(|v| {
                let ts: Vec<f64> = (0..n).filter(|&i| x[i] == *v && time[i].is_finite()).map(|i| time[i]).collect();
                ts.iter().sum::<f64>() / ts.len().max(1) as f64
            })
            .collect();
        let (a, b) = means.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| (a.min(*t), b.max(*t)));
        spread.push(format!("{sym} {:.1} s", b - a));
    }
    let what = if omega { "ω1, ω2, ω3 (the other states at the spiral's)" } else { "φ, θ and v1 (the other states at the spiral's)" };
    let caption = format!(
        "Basin of attraction of the steady spiral (m0 = 30 g, r_p1 = 0.5 cm, δ = 45°) over initial {what}: {:.1} % of the {n} starts converge within 200 s, in {:.1}–{:.1} s (median {:.1} s); the mean convergence time changes across the range by {}. Heat maps: convergence time on three orthogonal slices through the grid point nearest the target (×); grey: not converged.",
        percent(k, n),
        lo,
        hi,
        med,
        spread.join(", ")
    );
    let notes = vec![
        if omega { "range chosen: ω1, ω2, ω3 ∈ [−1, 1] rad/s (the spiral: ω = (0.284, −0.177, 0.259) rad/s)".into() } else { "ranges chosen: φ, θ ∈ [−80°, 80°], v1 ∈ [0.05, 0.5] m/s".into() },
        "converged = within 0.5°, 0.005 m/s, 0.01 rad/s of the spiral for 5 s (basin's defaults); the dissertation does not print its criterion".into(),
        if omega { "§5.2.4: of the three angular velocities only ω1 has a noticeable influence on the convergence time".into() } else { "§5.2.4: convergence is fast when pitch and roll are negative and the speed neither too high nor too low".into() },
    ];
    let fig = BasinFigure { base: map.base(), components: map.components.clone(), axes: axes.into_iter().map(|a| a.0).collect(), rows, summary, setup };
    Ok(Figure { data: FigureData::Basin(fig), caption, notes })
}
