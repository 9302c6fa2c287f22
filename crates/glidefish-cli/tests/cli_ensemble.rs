//! `glidefish basin` and `newton-region`: determinism over threads and blocks, checkpoint
//! and resume after an interruption (also after SIGKILL), outputs never half-written.

use std::path::Path;
use std::process::Output;
use std::time::{Duration, Instant};

mod common;
use common::{bin, tmpdir};

const BASIN: &[&str] = &["basin", "--vary", "phi=-60deg..60deg:5", "--vary", "theta=-60deg..40deg:4", "--vary", "v1=0.1m/s..0.4m/s:3", "--max-time", "150s", "--quiet"];

fn basin(out: &Path, extra: &[&str], threads: &str) -> Output {
    bin().env("RAYON_NUM_THREADS", threads).args(BASIN).arg("--out").arg(out).args(extra).output().unwrap()
}

#[test]
fn same_bytes_for_one_or_two_threads_and_any_block_size() {
    let d = tmpdir("det");
    let (a, b, c) = (d.join("a.csv"), d.join("b.csv"), d.join("c.csv"));
    assert!(basin(&a, &[], "1").status.success());
    assert!(basin(&b, &["--block", "7"], "2").status.success());
    assert!(basin(&c, &["--block", "1000"], "2").status.success());
    let (ta, tb, tc) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap(), std::fs::read(&c).unwrap());
    assert_eq!(ta, tb);
    assert_eq!(ta, tc);
    let text = String::from_utf8(ta).unwrap();
    assert_eq!(text.lines().count(), 1 + 60);
    assert!(text.lines().skip(1).all(|l| matches!(l.split(',').nth(4), Some("0" | "1"))), "{text}");
    // no checkpoint or partial file is left behind
    let left: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 3, "{left:?}");
}

#[test]
fn resume_after_a_stop_gives_the_rows_of_an_uninterrupted_run() {
    let d = tmpdir("resume");
    let (full, part) = (d.join("full.csv"), d.join("part.csv"));
    assert!(basin(&full, &["--block", "7"], "2").status.success());
    let o = basin(&part, &["--block", "7", "--stop-after-rows", "20"], "2");
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!part.exists(), "the final name must not exist before the run completes");
    assert!(d.join(".part.csv.ckpt").exists() && d.join(".part.csv.partial").exists());
    // without --resume the interrupted run is not silently overwritten
    let o = basin(&part, &["--block", "7"], "2");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
    // a different run cannot resume this checkpoint
    let o = bin().args(BASIN).args(["--dwell", "3s"]).arg("--out").arg(&part).arg("--resume").output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("different run"));
    let o = basin(&part, &["--block", "5", "--resume"], "1");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&full).unwrap(), std::fs::read(&part).unwrap());
}

#[test]
fn resume_after_sigkill_at_an_arbitrary_moment() {
    let d = tmpdir("kill");
    let (full, killed) = (d.join("full.csv"), d.join("killed.csv"));
    let args = ["newton-region", "--vary", "phi=-90deg..90deg:41", "--vary", "theta=-90deg..90deg:41", "--vary", "V=0.05m/s..0.6m/s:12", "--quiet", "--block", "64"];
    assert!(bin().args(args).arg("--out").arg(&full).status().unwrap().success());
    let mut child = bin().args(args).arg("--out").arg(&killed).spawn().unwrap();
    let ckpt = d.join(".killed.csv.ckpt");
    let t0 = Instant::now();
    // wait until some blocks are on disk, then kill without warning
    loop {
        if let Ok(t) = std::fs::read_to_string(&ckpt) {
            if !t.contains("\"rows\": 0,") && t.contains("rows") {
                break;
            }
        }
        if t0.elapsed() > Duration::from_secs(60) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = child.kill();
    let status = child.wait().unwrap();
    if status.success() {
        // the run finished before it could be killed: nothing to resume, still correct
        assert_eq!(std::fs::read(&full).unwrap(), std::fs::read(&killed).unwrap());
        return;
    }
    assert!(!killed.exists());
    let o = bin().args(args).arg("--out").arg(&killed).arg("--resume").output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&full).unwrap(), std::fs::read(&killed).unwrap());
}

#[test]
fn newton_region_marks_the_default_guess_as_target() {
    let d = tmpdir("nr");
    let out = d.join("nr.csv");
    let o = bin()
        .args(["newton-region", "--vary", "phi=-10deg,-80deg", "--vary", "theta=-10deg", "--quiet"])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    assert_eq!(row[col("phi_deg")], "-10.0");
    assert_eq!(row[col("plain_outcome")], "0", "{text}");
    assert_eq!(row[col("damped_outcome")], "0");
    let o = bin().args(["newton-region", "--vary", "gamma=1deg..2deg:2", "--out"]).arg(d.join("x.csv")).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn parquet_output_with_a_heat_map_or_a_clear_refusal_before_any_work() {
    let d = tmpdir("parquet");
    let out = d.join("basin.parquet");
    let plot = d.join("basin.png");
    let o = basin(&out, &["--plot", plot.to_str().unwrap()], "2");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    let left: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    if cfg!(feature = "parquet") {
        assert!(o.status.success(), "{err}");
        let bytes = std::fs::read(&out).unwrap();
        assert!(bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"), "not a Parquet file");
        for col in ["phi0_deg", "theta0_deg", "v10_m_s", "converged", "time_s", "final_w3_rad_s"] {
            assert!(bytes.windows(col.len()).any(|w| w == col.as_bytes()), "column {col} missing");
        }
        // the heat map is drawn from the typed rows
        assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
        let mut left = left;
        left.sort();
        assert_eq!(left, vec!["basin.parquet", "basin.png"], "no partial, checkpoint or temporary file remains");
        // the columns and values of the CSV of the same run (each cell read as f64)
        #[cfg(feature = "parquet")]
        {
            let csv = d.join("basin.csv");
            assert!(basin(&csv, &[], "1").status.success());
            let t = glidefish::ensemble::runner::parquet::read_table(&out).unwrap();
            let text = std::fs::read_to_string(&csv).unwrap();
            let mut lines = text.lines();
            assert_eq!(t.names, lines.next().unwrap().split(',').collect::<Vec<_>>());
            for (i, line) in lines.enumerate() {
                for (j, cell) in line.split(',').enumerate() {
                    // an empty cell (an absent quantity) is a null in Parquet, read as NaN
            let v: f64 = if cell.is_empty() { f64::NAN } else { cell.parse().unwrap() };
                    assert!(v.to_bits() == t.columns[j][i].to_bits() || (v.is_nan() && t.columns[j][i].is_nan()), "row {i}, {}", t.names[j]);
                }
            }
        }
    } else {
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("`parquet` feature"), "{err}");
        assert!(left.is_empty(), "nothing may be written: {left:?}");
    }
}

#[test]
fn a_plot_that_cannot_be_drawn_is_refused_before_the_run() {
    let d = tmpdir("badplot");
    let out = d.join("b.csv");
    for (extra, needle) in [
        (vec!["--plot", "x.jpg"], "unsupported figure format"),
        (vec!["--random", "10", "--plot", "x.png"], "heat maps need a grid"),
    ] {
        let o = basin(&out, &extra, "1");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "{err}");
    }
    // a grid the heat map cannot show is refused before the run, too
    let o = bin().args(["basin", "--vary", "phi=-60deg..60deg:3", "--quiet", "--plot", "x.svg", "--out"]).arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("two or three components"), "{err}");
    let left: Vec<_> = std::fs::read_dir(&d).unwrap().collect();
    assert!(left.is_empty(), "nothing may be written");
}

#[test]
fn slices_of_a_3d_grid_go_through_the_target_or_the_middle() {
    let d = tmpdir("slices");
    let svg = |how: &str| {
        let (out, plot) = (d.join(format!("{how}.csv")), d.join(format!("{how}.svg")));
        let o = basin(&out, &["--plot", plot.to_str().unwrap(), "--slices", how], "2");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(&plot).unwrap()
    };
    // grid φ −60, −30, 0, 30, 60°; θ −60, −26.7, 6.7, 40°; v1 0.1, 0.25, 0.4 m/s; the target
    // spiral is at φ −34.3°, θ −42.1°, v1 0.280 m/s
    let t = svg("target");
    // three significant digits and a true minus sign (issue 15: no four-decimal titles)
    for s in ["slice φ = −30 deg (target −34.3)", "slice θ = −26.7 deg (target −42.1)", "slice v1 = 0.25 m/s (target 0.28)"] {
        assert!(t.contains(s), "no '{s}' in the target slices");
    }
    let m = svg("middle");
    for s in ["slice φ = 0 deg", "slice θ = 6.67 deg", "slice v1 = 0.25 m/s"] {
        assert!(m.contains(s), "no '{s}' in the middle slices");
    }
    let o = basin(&d.join("x.csv"), &["--plot", "x.svg", "--slices", "corner"], "1");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--slices"));
}

#[test]
fn newton_region_maps_show_outcomes_as_categories_with_a_legend() {
    let d = tmpdir("categories");
    let (out, plot) = (d.join("n.csv"), d.join("n.svg"));
    let o = bin()
        .args(["newton-region", "--vary", "phi=-90deg..90deg:7", "--vary", "theta=-90deg..90deg:7", "--quiet", "--out"])
        .arg(&out)
        .arg("--plot")
        .arg(&plot)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&plot).unwrap();
    for label in ["Newton outcome", "0 target", "1 other physical root", "2 non-physical root", "3 failed"] {
        assert!(svg.contains(label), "no '{label}' in the figure");
    }
}

#[test]
fn a_finished_basin_map_says_how_many_starts_converged() {
    let d = tmpdir("summary");
    let out = d.join("b.csv");
    let o = bin()
        .args(["basin", "--vary", "phi=-60deg..60deg:3", "--vary", "theta=-60deg..40deg:2", "--max-time", "150s", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    let line = err.lines().find(|l| l.starts_with("basin: ")).unwrap_or_else(|| panic!("no summary in {err}"));
    // the counts in the line agree with the rows
    let rows = std::fs::read_to_string(&out).unwrap();
    let converged = rows.lines().skip(1).filter(|l| l.split(',').nth(4) == Some("0")).count();
    assert!(line.contains(&format!("{converged} of 6 starts converged")), "{line}");
    assert!(line.contains("reached the 150 s limit") && line.ends_with("0 failed"), "{line}");
}

/// Issue 16: a quantity that does not exist (the root of a failed start) is an empty cell,
/// never `NaN` or `inf`.
#[test]
fn failed_starts_have_empty_cells_not_nan() {
    let d = tmpdir("nr-nan");
    let out = d.join("nr.csv");
    // (φ, θ) = (−80°, 80°) fails with the trust region (Fig 5.1a)
    let o = bin().args(["newton-region", "--vary", "phi=-10deg,-80deg", "--vary", "theta=-10deg,80deg", "--quiet"]).arg("--out").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let mut failed = 0;
    for line in text.lines().skip(1) {
        let row: Vec<&str> = line.split(',').collect();
        for m in ["plain", "damped"] {
            if row[col(&format!("{m}_outcome"))] == "3" {
                failed += 1;
                assert_eq!(row[col(&format!("{m}_theta_deg"))], "", "{line}");
                assert_eq!(row[col(&format!("{m}_V_m_s"))], "", "{line}");
            } else {
                assert!(row[col(&format!("{m}_theta_deg"))].parse::<f64>().unwrap().is_finite(), "{line}");
            }
        }
    }
    assert!(failed > 0, "the grid has a failed start: {text}");
}
