//! Output formats of `glidefish simulate --out`, chosen by extension: .csv always, .parquet
//! with the `parquet` feature (a clear exit-2 message without it), anything else exit 2.

use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::{tmpdir};

fn simulate_to(out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glidefish"))
        .args(["simulate", "--duration", "2s", "--quiet", "--out"])
        .arg(out)
        .output()
        .unwrap()
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

#[test]
fn parquet_output_is_written_or_names_the_missing_feature() {
    let d = tmpdir("parquet");
    let path = d.join("run.parquet");
    let out = simulate_to(&path);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    if cfg!(feature = "parquet") {
        assert!(out.status.success(), "{err}");
        let bytes = std::fs::read(&path).unwrap();
        assert!(bytes.len() > 8 && bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"), "not a Parquet file");
        // every column name is in the file's schema, as in the CSV header
        for col in ["t_s", "z_m", "theta_deg", "V_m_s", "m0_cmd_kg", "q3"] {
            assert!(bytes.windows(col.len()).any(|w| w == col.as_bytes()), "column {col} missing");
        }
        assert_eq!(entries(&d), vec!["run.parquet"], "no temporary file may remain");
    } else {
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("`parquet` feature") && err.contains("--features parquet"), "{err}");
        assert!(entries(&d).is_empty(), "nothing may be written: {:?}", entries(&d));
    }
}

#[test]
fn unknown_output_extension_exits_2_naming_it() {
    let d = tmpdir("ext");
    for (name, needle) in [("run.txt", "\".txt\""), ("run", "(none)")] {
        let out = simulate_to(&d.join(name));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(needle) && err.contains(".csv") && err.contains(".parquet"), "{name}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(entries(&d).is_empty(), "nothing may be written: {:?}", entries(&d));
}

#[test]
fn csv_output_still_works_with_any_case_of_extension() {
    let d = tmpdir("csv");
    let path = d.join("run.CSV");
    let out = simulate_to(&path);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("t_s,x_m,y_m,z_m,"), "{}", &text[..text.len().min(80)]);
    assert_eq!(text.lines().count(), 1 + 21, "header and 0.1 s samples over 2 s");
}
