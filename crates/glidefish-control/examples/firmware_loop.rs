//! The firmware loop: the heading autopilot's step run against a sensor stream, as the
//! robot's control timer would run it, with the cost per step.
//!
//! ```text
//! cargo run --release -p glidefish-control --example firmware_loop -- [--steps N] [--law yaw|full] [CSV]
//! ```
//!
//! The stream (default `crates/glidefish-control/data/heading_stream.csv`, a synthesised one:
//! see its header) is replayed cyclically, its time carried on, for N steps (default 10⁶).
//! Reading and parsing the file happen before the loop; the loop is only the autopilot's
//! `step`. It prints the wall-clock nanoseconds per step (std's `Instant`, here in the example
//! only; the crate itself has no clock); `bench/firmware_callgrind.sh` counts instructions.

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use glidefish_control::heading::{GainLaw, HeadingAutopilot, HeadingSettings};
use glidefish_control::{Autopilot, Readings};

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("firmware_loop: {e}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<(), String> {
    let mut steps: u64 = 1_000_000;
    let mut full = false;
    let mut path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/heading_stream.csv").to_string();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--steps" => {
                let v = args.next().ok_or("--steps needs a value")?;
                steps = v.parse().map_err(|_| format!("--steps {v}: expected a whole number of steps"))?;
            }
            "--law" => match args.next().as_deref() {
                Some("yaw") => full = false,
                Some("full") => full = true,
                other => return Err(format!("--law {}: expected yaw (7.26) or full (7.25)", other.unwrap_or(""))),
            },
            _ if a.starts_with("--") => return Err(format!("unknown option {a} (allowed: --steps N, --law yaw|full, CSV path)")),
            _ => path = a,
        }
    }
    let (stream, period) = read_stream(&path)?;
    let mut settings = HeadingSettings::default();
    if full {
        // the steady glide the stream's motion decays to: θ_e = −30°, v = (0.27, 0, 0.02) m/s
        settings.gain = GainLaw::FullState { equilibrium: [0.0, (-30f64).to_radians(), 0.0, 0.27, 0.0, 0.02, 0.0, 0.0, 0.0] };
    }
    let mut ap = HeadingAutopilot::new(settings).map_err(|e| e.to_string())?;
    let lap = period * stream.len() as f64;
    let mut sum = 0.0;
    let mut saturated = 0u64;
    let start = Instant::now();
    for k in 0..steps {
        let i = (k % stream.len() as u64) as usize;
        let (t, r) = &stream[i];
        let t = t + lap * (k / stream.len() as u64) as f64;
        let c = ap.step(black_box(t), black_box(r));
        sum += c.tail.unwrap_or(0.0);
        saturated += ap.telemetry().saturated as u64;
    }
    let ns = start.elapsed().as_nanos() as f64;
    black_box(sum);
    println!("stream: {path} ({} samples, {:.3} s apart)", stream.len(), period);
    println!("law: {}", if full { "(7.25) full state" } else { "(7.26) yaw only" });
    println!("steps: {steps}");
    println!("ns per step: {:.1}", ns / steps.max(1) as f64);
    println!("saturated ticks: {:.1} %", 100.0 * saturated as f64 / steps.max(1) as f64);
    let tm = ap.telemetry();
    println!("last tick: e = {:.5} rad, s = {:.5} rad/s, tail = {:.5} rad", tm.e, tm.s, tm.tail);
    Ok(())
}

/// The stream's rows as (time, readings), and the sample period.
fn read_stream(path: &str) -> Result<(Vec<(f64, Readings)>, f64), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut rows = Vec::new();
    let mut header = true;
    for (n, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        if header {
            header = false;
            if line.trim() != "t,phi,theta,psi,w1,w2,w3,depth,v1,v2,v3" {
                return Err(format!("{path}:{}: header {line:?}: expected t,phi,theta,psi,w1,w2,w3,depth,v1,v2,v3", n + 1));
            }
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .enumerate()
            .map(|(i, f)| f.trim().parse::<f64>().map_err(|_| format!("{path}:{}: column {}: {f:?} is not a number", n + 1, i + 1)))
            .collect::<Result<_, _>>()?;
        if v.len() != 11 {
            return Err(format!("{path}:{}: {} columns, expected 11", n + 1, v.len()));
        }
        rows.push((v[0], Readings { attitude: [v[1], v[2], v[3]], rates: [v[4], v[5], v[6]], depth: v[7], velocity: Some([v[8], v[9], v[10]]), position: None }));
    }
    if rows.len() < 2 {
        return Err(format!("{path}: needs at least two samples"));
    }
    let period = rows[1].0 - rows[0].0;
    if !(period > 0.0) {
        return Err(format!("{path}: the first two times do not increase"));
    }
    Ok((rows, period))
}
