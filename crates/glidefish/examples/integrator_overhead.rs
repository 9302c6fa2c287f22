//! How the time of a basin trajectory divides between the vector field and the integrator
//! (issue: ensembles, "integrator overhead per step under 30 % of the field evaluations").
//!
//! For each of N seeded starts in the Fig 5.2 box (the starts of `bench/peer_basin.py`):
//!
//! 1. **record** — run it once with a field that records every (input, output) pair;
//! 2. **whole run** — time the run as it is;
//! 3. **field** — time the model's vector field alone on the recorded inputs, twice:
//!    *independent* (one evaluation after another, free to overlap) and *chained* (each
//!    input made to wait for the previous output, as each stage of an explicit Runge–Kutta
//!    step waits for the one before; this is the cost the integrator actually sees);
//! 4. **replay** — time the same run with a field that hands back the recorded outputs in
//!    order (the integrator takes exactly the same steps: this is checked bit for bit), so
//!    what remains is the integrator plus the loop around it;
//! 5. **walk** — time the replay field alone, and subtract it from (4).
//!
//! The integrator's overhead is (4) − (5). As a cross-check, (2) − [(4) − (5)] estimates the
//! field's share of the run, which should come out close to the chained time of (3).
//!
//! It does this for the bare integrator (`Dopri5::step_projected` with the quaternion
//! projection, to the same final time) and for the basin run (the same plus the convergence
//! checks on the dense output). Each timing is the best of `repeats`, per trajectory, summed.
//! Under `valgrind --tool=callgrind --toggle-collect='integrator_overhead::phase_full'` (and
//! the other phases) with `repeats` = 1, the phases give instruction counts instead.
//!
//! `cargo run --release -p glidefish --example integrator_overhead -- [n] [seed] [repeats] [bare|basin]`

use std::cell::{Cell, RefCell};
use std::hint::black_box;
use std::time::Instant;

use glidefish::dynamics::{self, Controls, Model, State};
use glidefish::ensemble::basin::{self, BasinOutcome, BasinSpec};
use glidefish::sim::dopri::{Dopri5, DopriOptions};

mod common;

type Tape = Vec<(State, State)>;

/// Best wall time of `repeats` runs of `f` (s).
fn best_of(repeats: usize, mut f: impl FnMut()) -> f64 {
    (0..repeats)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The bare integrator: accepted steps to `t_end`, projecting the quaternion after each.
fn integrate<F: Fn(f64, &State) -> State>(f: &F, x0: State, t_end: f64, o: DopriOptions) -> (State, u64) {
    let mut s = Dopri5::new(f, 0.0, x0, o).expect("valid start");
    while s.t() < t_end {
        s.step_projected(f, t_end, &dynamics::project_quaternion).expect("the recorded run succeeded");
    }
    (*s.y(), s.stats.evaluations)
}

#[derive(Default)]
struct Split {
    full: f64,
    field: f64,
    chain: f64,
    replay: f64,
    walk: f64,
    evaluations: u64,
}

impl Split {
    fn overhead(&self) -> f64 {
        self.replay - self.walk
    }
}

/// A run that can be repeated with any field (generic, so that the field is inlined into
/// the integrator as in the real run). Returns a description of how it ended.
trait Run {
    fn run<F: Fn(f64, &State) -> State>(&self, f: &F) -> String;
}

struct BasinRun<'a> {
    spec: &'a BasinSpec<'a>,
    x0: State,
}

impl Run for BasinRun<'_> {
    fn run<F: Fn(f64, &State) -> State>(&self, f: &F) -> String {
        format!("{:?}", basin::run_with_field(self.spec, f, self.x0))
    }
}

struct BareRun {
    x0: State,
    t_end: f64,
    options: DopriOptions,
}

impl Run for BareRun {
    fn run<F: Fn(f64, &State) -> State>(&self, f: &F) -> String {
        format!("{:?}", integrate(f, self.x0, self.t_end, self.options))
    }
}

/// Record `r`, then time the field, the replay and the walk for it.
fn split<R: Run>(model: &Model, u: &Controls, repeats: usize, r: &R) -> Split {
    let tape: RefCell<Tape> = RefCell::new(Vec::new());
    let recording = |_t: f64, y: &State| {
        let out = model.field(y, u);
        tape.borrow_mut().push((*y, out));
        out
    };
    let recorded = r.run(&recording);
    let tape = tape.into_inner();

    // the replay must follow the recorded path exactly
    let i = Cell::new(0usize);
    let checking = |_t: f64, y: &State| {
        let (x, out) = &tape[i.get()];
        assert!(x.iter().zip(y.iter()).all(|(a, b)| a.to_bits() == b.to_bits()), "replay left the recorded path at evaluation {}", i.get());
        i.set(i.get() + 1);
        *out
    };
    assert_eq!(r.run(&checking), recorded, "the replay must end as the recorded run did");
    assert_eq!(i.get(), tape.len());

    let full = best_of(repeats, || phase_full(r, model, u));
    let field = best_of(repeats, || phase_field(&tape, model, u));
    let chain = best_of(repeats, || phase_field_chain(&tape, model, u));
    let replay = best_of(repeats, || phase_replay(r, &tape));
    let walk = best_of(repeats, || phase_walk(&tape));
    Split { full, field, chain, replay, walk, evaluations: tape.len() as u64 }
}

// The measured phases, kept out of line so that `valgrind --tool=callgrind` can count each
// one's instructions (see bench/README.md).

#[inline(never)]
fn phase_full<R: Run>(r: &R, model: &Model, u: &Controls) {
    black_box(r.run(&|_t: f64, y: &State| model.field(y, u)));
}

/// The field on the recorded inputs, one after another (independent evaluations).
#[inline(never)]
fn phase_field(tape: &Tape, model: &Model, u: &Controls) {
    for (x, _) in tape {
        black_box(black_box(model).field(black_box(x), black_box(u)));
    }
}

/// The field on the recorded inputs, each input made to wait for the previous output (by
/// adding 0·Σ outputs to each component), as every evaluation of an explicit Runge–Kutta step waits for
/// the one before.
#[inline(never)]
fn phase_field_chain(tape: &Tape, model: &Model, u: &Controls) {
    let mut carry = 0.0;
    for (x, _) in tape {
        let xi = x.map(|v| v + carry);
        let out = black_box(black_box(model).field(&xi, black_box(u)));
        carry = 0.0 * out.sum();
    }
    black_box(carry);
}

/// The run with a field that hands back the recorded outputs in order.
#[inline(never)]
fn phase_replay<R: Run>(r: &R, tape: &Tape) {
    let i = Cell::new(0usize);
    black_box(r.run(&|_t: f64, y: &State| replayed(tape, &i, y)));
}

/// The replaying field alone, on the recorded inputs.
#[inline(never)]
fn phase_walk(tape: &Tape) {
    let i = Cell::new(0usize);
    for (x, _) in tape {
        black_box(replayed(tape, &i, black_box(x)));
    }
}

#[inline(always)]
fn replayed(tape: &Tape, i: &Cell<usize>, y: &State) -> State {
    black_box(y);
    let k = i.get();
    i.set(k + 1);
    tape[k].1
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: f64| args.get(i).and_then(|s| s.parse::<f64>().ok()).unwrap_or(d);
    let n = num(0, 200.0) as u64;
    let seed = num(1, 1.0) as u64;
    let repeats = num(2, 20.0).max(1.0) as usize;
    // "bare" or "basin" measures only that kind (for instruction counts under callgrind)
    let only = args.get(3).map(String::as_str);

    let bench = common::BasinBench::new();
    let (model, u) = (&bench.model, bench.controls);
    let spec = bench.spec(200.0);
    let mut basin_split = Split::default();
    let mut bare_split = Split::default();
    let mut steps = 0u64;
    for p in bench.starts(n, seed) {
        let x0 = dynamics::state_from_euler([0.0; 3], p[0], p[1], p[2], [p[3], p[4], p[5]], [p[6], p[7], p[8]]);
        let outcome: BasinOutcome = basin::run_with_field(&spec, &|_t, y| model.field(y, &u), x0);
        steps += outcome.steps;
        let b = if only != Some("bare") { split(model, &u, repeats, &BasinRun { spec: &spec, x0 }) } else { Split::default() };
        let i = if only != Some("basin") { split(model, &u, repeats, &BareRun { x0, t_end: outcome.final_time, options: spec.integrator }) } else { Split::default() };
        for (acc, s) in [(&mut basin_split, b), (&mut bare_split, i)] {
            acc.full += s.full;
            acc.field += s.field;
            acc.chain += s.chain;
            acc.replay += s.replay;
            acc.walk += s.walk;
            acc.evaluations += s.evaluations;
        }
    }
    let per = |x: f64, m: u64| x / m as f64 * 1e9;
    println!("{n} basin trajectories (seed {seed}), best of {repeats} per trajectory; {steps} accepted steps, {} field evaluations", basin_split.evaluations.max(bare_split.evaluations));
    println!(
        "  field alone on the recorded states: {:.1} ns per evaluation independent, {:.1} ns chained (each waiting for the last, as in a Runge–Kutta step)",
        per(basin_split.field, basin_split.evaluations),
        per(basin_split.chain, basin_split.evaluations)
    );
    for (name, s) in [("bare integrator (Dopri5::step_projected with the quaternion projection)", &bare_split), ("basin run (integrator + projection + convergence checks)", &basin_split)] {
        let in_situ = s.full - s.overhead();
        println!("  {name}:");
        println!(
            "    whole run {:.3} ms; replayed {:.3} ms less {:.3} ms for the replayed field = {:.1} ns per evaluation besides the field",
            s.full * 1e3,
            s.replay * 1e3,
            s.walk * 1e3,
            per(s.overhead(), s.evaluations)
        );
        println!(
            "    = {:.1} % of the field's time chained ({:.1} ns), {:.1} % of it independent ({:.1} ns), {:.1} % of the field's share of the run ({:.1} ns: whole run less the rest)",
            100.0 * s.overhead() / s.chain,
            per(s.chain, s.evaluations),
            100.0 * s.overhead() / s.field,
            per(s.field, s.evaluations),
            100.0 * s.overhead() / in_situ,
            per(in_situ, s.evaluations)
        );
    }
}
