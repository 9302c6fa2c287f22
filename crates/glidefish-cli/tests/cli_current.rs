//! `[current]` in a scenario file (issue 12, first piece): a uniform constant current.

mod common;
use common::{run, tmpdir};

fn final_position(o: &std::process::Output) -> [f64; 3] {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let last: Vec<f64> = lines.last().unwrap().split(',').map(|c| c.parse().unwrap_or(f64::NAN)).collect();
    let col = |name: &str| last[header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("{name} in {header:?}"))];
    [col("x_m"), col("y_m"), col("z_m")]
}

#[test]
fn a_current_carries_the_glider_and_a_bad_one_names_the_field() {
    let d = tmpdir("current");
    let base = "vehicle = \"grace\"\nduration = \"60s\"\nsample_interval = \"1s\"\n[controls]\nm0 = \"40g\"\nr_p1 = \"0.5cm\"\ntail = \"0deg\"\n";
    let still = d.join("still.toml");
    std::fs::write(&still, base).unwrap();
    let moving = d.join("moving.toml");
    std::fs::write(&moving, format!("{base}[current]\nvelocity = [\"0m/s\", \"0.05m/s\", \"0m/s\"]\n")).unwrap();
    let a = final_position(&run(&["simulate", still.to_str().unwrap(), "--out", "-", "-q"]));
    let b = final_position(&run(&["simulate", moving.to_str().unwrap(), "--out", "-", "-q"]));
    // 60 s at 0.05 m/s along y: 3 m of drift, nothing else changes (to the integrator's tolerance)
    assert!((b[1] - a[1] - 3.0).abs() < 1e-6 && (b[0] - a[0]).abs() < 1e-6 && (b[2] - a[2]).abs() < 1e-6, "{a:?} {b:?}");
    let bad = d.join("bad.toml");
    std::fs::write(&bad, format!("{base}[current]\nvelocity = [\"20m/s\", \"0m/s\", \"0m/s\"]\n")).unwrap();
    let o = run(&["simulate", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("current.velocity") && e.contains("at most 10 m/s"), "{e}");
    let unit = d.join("unit.toml");
    std::fs::write(&unit, format!("{base}[current]\nvelocity = [\"0.05\", \"0m/s\", \"0m/s\"]\n")).unwrap();
    let o = run(&["simulate", unit.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("current.velocity[0]"));
}
