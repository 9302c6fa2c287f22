//! scipy as an oracle for the Butterworth design of §6.4.1 (eqs 6.58–6.60):
//! `scipy.signal.butter(2, f_c, fs=f_s)` is the bilinear-transform design with the cut-off
//! prewarped, so its (b, a) must equal our (a0, a1, a2), (1, b1, b2) to rounding. Tolerance
//! 1e-12 absolute (the coefficients are O(1); both compute them in a few dozen flops, and
//! scipy goes through poles and zeros, so agreement is to a few ε, not bit for bit).
//! Skips, with the reason printed, when python3 or scipy is missing.

use std::process::Command;

use glidefish::control::filters::ButterworthCoefficients;

mod common;

const DESIGNS: [(f64, f64); 7] = [(50.0, 10.0), (100.0, 1.0), (10.0, 4.9), (1000.0, 50.0), (2.0, 0.5), (50.0, 0.5), (200.0, 99.0)];

#[test]
fn butterworth_matches_scipy_signal_butter() {
    if let Some(why) = common::python_unavailable("scipy.signal") {
        eprintln!("SKIPPED butterworth_matches_scipy_signal_butter: {why}; install with `pip install numpy scipy`");
        return;
    }
    let script = format!(
        "import scipy.signal as s\nfor fs, fc in {:?}:\n    b, a = s.butter(2, fc, btype='low', fs=fs)\n    print(' '.join(repr(float(v)) for v in list(b) + list(a)))\n",
        DESIGNS.to_vec() // Debug of [(f64, f64)] is a Python list of tuples
    );
    let out = Command::new("python3").args(["-c", &script]).output().expect("python3 runs");
    assert!(out.status.success(), "the scipy script failed: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), DESIGNS.len());
    let mut worst = 0.0f64;
    for (&(fs, fc), line) in DESIGNS.iter().zip(lines) {
        let v: Vec<f64> = line.split_whitespace().map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), 6);
        assert_eq!(v[3], 1.0, "scipy normalises a[0] = 1");
        let c = ButterworthCoefficients::design(fs, fc).unwrap();
        let ours = [c.a0, c.a1, c.a2, 1.0, c.b1, c.b2];
        let d = ours.iter().zip(&v).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        eprintln!("f_s = {fs} Hz, f_c = {fc} Hz: max |ours − scipy| = {d:.2e}");
        assert!(d < 1e-12, "f_s = {fs}, f_c = {fc}: ours {ours:?} vs scipy {v:?}");
        worst = worst.max(d);
    }
    eprintln!("max coefficient difference to scipy.signal.butter: {worst:.2e}");
}
