//! `glidefish track design` (issue 13, items 2 and 4): the H∞ tracking feedback at the
//! operating spiral, with the printed and the low-pass weights, its file, and its errors.

mod common;

use common::{json, run};

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn bad_input_is_named_and_exits_2() {
    for (args, want) in [
        (vec!["track", "design", "--outputs", "phi,gamma"], "--outputs: unknown output \"gamma\""),
        (vec!["track", "design", "--outputs", "phi,theta"], "the printed weights are for the outputs phi,theta,v1"),
        (vec!["track", "design", "--order", "12"], "--order 12: order 12: allowed 0 to 11"),
        (vec!["track", "design", "--m0", "300g"], "m0 = 300g is outside the actuator range"),
        (vec!["track", "design", "--m0", "30g", "--curvature", "1/m"], "not both"),
        (vec!["track", "design", "--curvature", "1/m"], "--torsion is required with the helix"),
        (vec!["track", "design", "--bandwidth", "1rad/s"], "give them with --weights low-pass"),
        (vec!["track", "design", "--weights", "low-pass", "--peak", "0.5"], "peak M = 0.5: allowed finite and above 1"),
        (vec!["track", "design", "--out", "k.txt"], "the controller file is JSON"),
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
    // under --format json the error is also a JSON object on standard output
    let o = run(&["track", "design", "--order", "12"]);
    assert_eq!(json(&o)["kind"], "bad_input");
}
