//! `glidefish simulate` with the `[current]` tables and `[disturbance]` (issue 12, item 2).

mod common;
use common::{run, tmpdir};

fn last_row(o: &std::process::Output) -> (Vec<String>, Vec<f64>) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let last: Vec<f64> = lines.last().unwrap().split(',').map(|c| c.parse().unwrap_or(f64::NAN)).collect();
    (header, last)
}

fn col(h: &[String], row: &[f64], name: &str) -> f64 {
    row[h.iter().position(|x| x == name).unwrap_or_else(|| panic!("{name} in {h:?}"))]
}

const BASE: &str = "vehicle = \"grace\"\nduration = \"60s\"\nsample_interval = \"1s\"\n[controls]\nm0 = \"40g\"\nr_p1 = \"0.5cm\"\ntail = \"0deg\"\n[initial]\nphi = \"0deg\"\ntheta = \"-20deg\"\nvelocity = [\"0.25m/s\", \"0m/s\", \"0m/s\"]\nvertical_rate = \"0rad/s\"\n";

#[test]
fn a_sheared_current_and_a_yaw_moment_change_the_run() {
    let d = tmpdir("current_profile");
    let write = |name: &str, extra: &str| {
        let p = d.join(name);
        std::fs::write(&p, format!("{BASE}{extra}")).unwrap();
        p
    };
    let still = write("still.toml", "");
    let shear = write("shear.toml", "[current]\nprofile = [[\"0m\", \"0m/s\", \"0m/s\", \"0m/s\"], [\"100m\", \"0m/s\", \"0.2m/s\", \"0m/s\"]]\n");
    let yaw = write("yaw.toml", "[disturbance]\nyaw_moment = \"1e-3N*m\"\n");
    let sim = |p: &std::path::Path| last_row(&run(&["simulate", p.to_str().unwrap(), "--out", "-", "-q"]));
    let (h, a) = sim(&still);
    let (_, b) = sim(&shear);
    let (_, c) = sim(&yaw);
    // the shear (0.002 /s east) carries the descending glider east
    let (ya, yb) = (col(&h, &a, "y_m"), col(&h, &b, "y_m"));
    assert!(ya.abs() < 1e-9 && yb > 0.1, "still y = {ya}, sheared y = {yb}");
    // the yaw moment turns a symmetric glide
    let (pa, pc) = (col(&h, &a, "psi_deg"), col(&h, &c, "psi_deg"));
    assert!(pa.abs() < 1e-9 && pc.abs() > 1.0, "still ψ = {pa}, pushed ψ = {pc}");
}

#[test]
fn bad_tables_and_a_random_walk_in_the_open_loop_are_exit_2() {
    let d = tmpdir("current_profile_bad");
    let cases = [
        ("order.toml", "[current]\nseries = [[\"5s\", \"0m/s\", \"0m/s\", \"0m/s\"],\n [\"1s\", \"0m/s\", \"0m/s\", \"0m/s\"]]\n", ":15: current.series[1]"),
        ("moment.toml", "[disturbance]\nyaw_moment = \"5N*m\"\n", ":14: disturbance.yaw_moment"),
        ("walk.toml", "[disturbance]\nrandom_walk = { intensity = \"1e-5N*m/sqrt(s)\", seed = 1 }\n", ":14: disturbance.random_walk"),
    ];
    for (name, extra, want) in cases {
        let p = d.join(name);
        std::fs::write(&p, format!("{BASE}{extra}")).unwrap();
        let o = run(&["simulate", p.to_str().unwrap(), "-q"]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert!(e.contains(want), "{name}: {e}");
    }
}
