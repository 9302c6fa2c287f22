//! The H∞ 2-DOF loop of §8.4 on the full model (Grace, the §8.4 start, the constant reference
//! κ = 0.95/m, τ = 0.73/m, V = 0.22 m/s, 60 s at 10 Hz): what the designed controllers do.
//!
//! - The printed weights give γ = the feedthrough bound 0.1 and a controller that is nearly
//!   zero, so the 2-DOF loop converges as the feedforward alone does (measured 28.8 s against
//!   29.0 s to 5 %, 37.7 s against 37.9 s to 2 %): the dissertation's "under 10 s" is not
//!   reached with its printed weights. Tolerance ±1 s: the loops differ only by the ~1e-16
//!   feedback and the ZOH rounding.
//! - The low-pass design (γ = 0.7677, linear sensitivity bandwidth 0.38 rad/s), full order,
//!   asks more of the actuators than their rate limits allow (the pump's assumed 2 g/s): on the
//!   full model it saturates (24 % of ticks) and does not converge in 60 s.

use glidefish::tracking::reference::Reference;
use glidefish::tracking::run::{feedback, run, Feedback, Law, TrackRequest};
use glidefish::vehicle::builtin;

#[test]
fn the_printed_hinf_feedback_is_the_feedforward_and_the_low_pass_one_saturates() {
    let v = builtin::load("grace").unwrap();
    let r = Reference::section_8_4();
    let fly = |law| {
        let mut req = TrackRequest::section_8_4(law);
        req.reference = r;
        req.duration = 60.0;
        run(&v, &req).unwrap().metrics
    };
    let ff = fly(Law::Feedforward);
    let printed = fly(Law::TwoDof(feedback(&v, &r, Feedback::HinfPrinted).unwrap()));
    for band in 0..2 {
        let (a, b) = (ff.convergence_time[band].unwrap(), printed.convergence_time[band].unwrap());
        assert!((a - b).abs() < 1.0, "band {band}: feedforward {a} s, printed H∞ 2-DOF {b} s");
    }
    assert!(printed.convergence_time[0].unwrap() > 10.0);
    let full = fly(Law::TwoDof(feedback(&v, &r, Feedback::HinfLowPassFull).unwrap()));
    assert!(full.convergence_time[0].is_none() && full.saturated_share > 0.1, "{:?} {}", full.convergence_time, full.saturated_share);
}
