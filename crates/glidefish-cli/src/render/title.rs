//! Figure titles from what a run was given: every control as it acts over the whole run
//! (a schedule's changes, not only its first value), numbers with at most three significant
//! digits and never "−0".

use glidefish::sim::{ControlSchedule, Schedule};

use super::style::number;

/// At most this many changes of one control are spelled out; more are summarised.
const MAX_CHANGES: usize = 3;

/// "m0 = 30 g", or "tail = 45 deg → 0 deg (120–125 s)" for a schedule: each change with the
/// times over which it ramps. `scale` takes the SI value to `unit`.
pub fn control(name: &str, s: &Schedule, scale: f64, unit: &str) -> String {
    let knots = s.knots();
    let v = |x: f64| number(x * scale, 3);
    // changes: (from, to, t_start, t_end) between consecutive knots of different value
    let changes: Vec<(f64, f64, f64, f64)> = knots.windows(2).filter(|w| v(w[0].1) != v(w[1].1)).map(|w| (w[0].1, w[1].1, w[0].0, w[1].0)).collect();
    let Some(first) = knots.first() else { return format!("{name} = none") };
    if changes.is_empty() {
        return format!("{name} = {} {unit}", v(first.1));
    }
    if changes.len() > MAX_CHANGES {
        let (lo, hi) = knots.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), k| (a.min(k.1), b.max(k.1)));
        let (t0, t1) = (changes[0].2, changes[changes.len() - 1].3);
        return format!("{name} {} … {} {unit} ({} changes, {}–{} s)", v(lo), v(hi), changes.len(), number(t0, 4), number(t1, 4));
    }
    let mut text = format!("{name} = {} {unit}", v(first.1));
    for (_, to, ta, tb) in &changes {
        let when = if ta == tb { format!("at {} s", number(*ta, 4)) } else { format!("{}–{} s", number(*ta, 4), number(*tb, 4)) };
        text += &format!(" → {} {unit} ({when})", v(*to));
    }
    text
}

/// The controls of a run: "m0 = 30 g, r_p1 = 0.5 cm, tail = 45 deg → 0 deg (120–125 s)".
pub fn controls(s: &ControlSchedule) -> String {
    [control("m0", &s.m0, 1e3, "g"), control("r_p1", &s.r_p1, 1e2, "cm"), control("tail", &s.tail, 180.0 / std::f64::consts::PI, "deg")].join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deg(x: f64) -> f64 {
        x.to_radians()
    }

    #[test]
    fn a_schedule_shows_its_changes() {
        // examples/scenarios/rp1-step.toml (defect 12 of issue 15: the title said "tail = 45.0 deg")
        let s = ControlSchedule {
            m0: Schedule::constant(0.03),
            r_p1: Schedule::piecewise_linear(vec![(0.0, 0.005), (120.0, 0.005), (130.0, 0.007)]).unwrap(),
            tail: Schedule::piecewise_linear(vec![(0.0, deg(45.0)), (120.0, deg(45.0)), (125.0, deg(0.0))]).unwrap(),
        };
        assert_eq!(controls(&s), "m0 = 30 g, r_p1 = 0.5 cm → 0.7 cm (120–130 s), tail = 45 deg → 0 deg (120–125 s)");
    }

    #[test]
    fn constants_and_many_changes() {
        assert_eq!(control("tail", &Schedule::constant(deg(-0.0)), 180.0 / std::f64::consts::PI, "deg"), "tail = 0 deg");
        let zig: Vec<(f64, f64)> = (0..10).map(|i| (i as f64 * 10.0, if i % 2 == 0 { 0.003 } else { 0.006 })).collect();
        let s = Schedule::piecewise_linear(zig).unwrap();
        assert_eq!(control("r_p1", &s, 1e2, "cm"), "r_p1 0.3 … 0.6 cm (9 changes, 0–90 s)");
    }
}
