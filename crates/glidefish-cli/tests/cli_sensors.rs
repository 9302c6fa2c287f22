//! `[sensors]` in a scenario file (issue 12, item 3): read and checked by every command that
//! reads scenarios; the open-loop `simulate` does not use the instruments.

mod common;
use common::{run, tmpdir};

#[test]
fn a_sensors_table_leaves_simulate_unchanged_and_a_bad_one_exits_2_naming_the_field() {
    let d = tmpdir("sensors");
    let base = "vehicle = \"grace\"\nduration = \"20s\"\nsample_interval = \"1s\"\n[controls]\nm0 = \"40g\"\nr_p1 = \"0.5cm\"\ntail = \"0deg\"\n";
    let plain = d.join("plain.toml");
    std::fs::write(&plain, base).unwrap();
    let with = d.join("with.toml");
    std::fs::write(&with, format!("{base}[sensors]\npreset = \"grace\"\nseed = 3\nattitude = {{ rate = \"10 Hz\", noise = \"0.5 deg\", bias = \"0 deg\", quantum = \"0.1 deg\" }}\n")).unwrap();
    let a = run(&["simulate", plain.to_str().unwrap(), "--out", "-", "-q"]);
    let b = run(&["simulate", with.to_str().unwrap(), "--out", "-", "-q"]);
    assert!(a.status.success() && b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    assert_eq!(a.stdout, b.stdout);
    let bad = d.join("bad.toml");
    std::fs::write(&bad, format!("{base}[sensors.depth]\nrate = \"5000 Hz\"\n")).unwrap();
    let o = run(&["simulate", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("bad.toml:9: sensors.depth.rate = \"5000 Hz\"") && e.contains("at most 1000 Hz"), "{e}");
}
