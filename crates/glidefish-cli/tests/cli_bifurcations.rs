//! `glidefish bifurcations spiral` end to end: the cells and curves files, the figure, the
//! summary, and exit code 2 naming the flag for bad input.

mod common;
use common::{run, tmpdir};

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn the_miniature_glider_map_writes_cells_curves_and_a_figure() {
    let d = tmpdir("map");
    let (cells, curves, fig) = (d.join("regions.csv"), d.join("curves.csv"), d.join("regions.svg"));
    let o = run(&["bifurcations", "spiral", "--x", "m0=5g..40g", "--y", "tail=5deg..60deg", "--rp1", "0.3cm", "--grid", "36x56", "--out", cells.to_str().unwrap(), "--curves", curves.to_str().unwrap(), "--plot", fig.to_str().unwrap()]);
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), text(&o.stderr));
    let c = std::fs::read_to_string(&cells).unwrap();
    let mut lines = c.lines();
    assert_eq!(lines.next().unwrap(), "m0_kg,r_p1_m,tail_deg,spirals,stable_spirals,class,class_code");
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 36 * 56);
    assert!(rows.iter().any(|r| r.ends_with(",3,2,coexisting,2")));
    assert!(rows.iter().any(|r| r.contains(",only_unstable,3")));
    let k = std::fs::read_to_string(&curves).unwrap();
    assert!(k.starts_with("curve,kind,label,index,m0_kg,r_p1_m,tail_deg,theta_deg"), "{}", &k[..80]);
    assert!(k.lines().any(|l| l.contains(",fold,LP,")) && k.lines().any(|l| l.contains(",hopf,H,")) && k.lines().any(|l| l.contains(",fold,CP,")));
    let svg = std::fs::read_to_string(&fig).unwrap();
    assert!(svg.contains("<svg") && svg.contains("fold (LP)") && svg.contains("Hopf (H)"));
    let err = text(&o.stderr);
    assert!(err.contains("cusp (CP) at m0 = 16.7071 g"), "{err}");
    assert!(err.contains("up to 3 coexisting spirals"), "{err}");
}

#[test]
fn json_cells_go_to_standard_output() {
    let o = run(&["bifurcations", "spiral", "--x", "m0=14g..16g", "--y", "tail=38deg..40deg", "--rp1", "0.3cm", "--grid", "3x3", "--format", "json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let cells = v.as_array().unwrap();
    assert_eq!(cells.len(), 9);
    assert!(cells.iter().all(|c| c.get("class").is_some() && c.get("spirals").is_some()));
}

#[test]
fn grace_in_its_actuator_box_has_one_stable_spiral_everywhere() {
    let o = run(&["bifurcations", "spiral", "--vehicle", "grace", "--x", "m0=5g..100g", "--y", "tail=5deg..60deg", "--rp1", "0.5cm", "--grid", "12x12"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert_eq!(out.lines().filter(|l| l.ends_with(",one_stable,1")).count(), 144, "{out}");
    assert!(text(&o.stderr).contains("no folds or Hopf points"), "{}", text(&o.stderr));
}

#[test]
fn bad_input_exits_2_naming_the_flag() {
    let cases: &[(&[&str], &str)] = &[
        (&["--x", "m0=5g..40g", "--y", "tail=5deg..60deg"], "--rp1 is needed"),
        (&["--x", "m0=5g..40g", "--y", "m0=5g..60g", "--rp1", "0.3cm"], "--x and --y"),
        (&["--x", "mass=5g..40g", "--y", "tail=5deg..60deg", "--rp1", "0.3cm"], "--x: unknown control \"mass\""),
        (&["--x", "m0=5..40", "--y", "tail=5deg..60deg", "--rp1", "0.3cm"], "--x (from)"),
        (&["--x", "m0=40g..5g", "--y", "tail=5deg..60deg", "--rp1", "0.3cm"], "--x m0=40g..5g"),
        (&["--x", "m0=5g..40g", "--y", "tail=5deg", "--rp1", "0.3cm"], "--y tail=5deg"),
        (&["--x", "m0=5g..40g", "--y", "tail=5deg..60deg", "--rp1", "0.3cm", "--grid", "1x10"], "--grid 1x10"),
        (&["--x", "m0=5g..40g", "--y", "tail=5deg..60deg", "--rp1", "0.3cm", "--m0", "10g"], "--m0: m0 is already an axis"),
        (&["--x", "m0=5g..40g", "--y", "tail=5deg..60deg", "--rp1", "0.3cm", "--plot", "a.jpg"], "'--plot <PLOT>': a.jpg: unsupported figure format"),
    ];
    for (args, msg) in cases {
        let mut a = vec!["bifurcations", "spiral"];
        a.extend_from_slice(args);
        let o = run(&a);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
        assert!(text(&o.stderr).contains(msg), "{args:?}: {}", text(&o.stderr));
    }
}

#[test]
fn help_documents_the_grammar() {
    let o = run(&["bifurcations", "spiral", "--help"]);
    assert!(o.status.success());
    let h = text(&o.stdout);
    for k in ["--x", "--y", "--grid", "--curves", "--plot", "m0=5g..40g", "NXxNY"] {
        assert!(h.contains(k), "{k} missing from --help");
    }
}
