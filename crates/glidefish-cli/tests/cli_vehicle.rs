//! `glidefish vehicle list | show | check`, run as a process: malformed files exit with code 2
//! and a message naming the field (and line); nothing panics.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

fn glidefish(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glidefish"))
        .args(args)
        .output()
        .expect("run the glidefish binary")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A fresh file under the system temp dir, unique per process and call.
fn temp_file(name: &str, contents: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let dir =
        std::env::temp_dir().join(format!("glidefish-cli-vehicle-{}-{n}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create temp dir");
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, contents).expect("write temp file");
    path
}

fn remove(path: &Path) {
    if let Some(dir) = path.parent() {
        let _ = std::fs::remove_dir_all(dir);
    }
}

fn base() -> &'static str {
    glidefish::vehicle::builtin::source("miniature-glider").expect("built-in")
}

fn edit(text: &str, old: &str, new: &str) -> String {
    assert_eq!(
        text.matches(old).count(),
        1,
        "fixture text {old:?} must occur once"
    );
    text.replacen(old, new, 1)
}

fn line_of(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} not in text"));
    text[..at].matches('\n').count() + 1
}

const M1: &str = r#"m1      = { value = "3.88 kg", provenance = "printed", note = "Table 5.1" }"#;
const M3: &str = r#"m3      = { value = "5.32 kg", provenance = "printed", note = "Table 5.1" }"#;

/// (name, file text, text stderr must contain, line needle).
fn cases() -> Vec<(&'static str, String, &'static str, Option<&'static str>)> {
    let b = base();
    vec![
        (
            "negative-mass",
            edit(b, r#""3.88 kg""#, r#""-3.88 kg""#),
            "mass.m1",
            Some("-3.88 kg"),
        ),
        (
            "nan",
            edit(b, r#""9.9 kg""#, r#""NaN kg""#),
            "mass.m2",
            Some("NaN kg"),
        ),
        (
            "unknown-field",
            edit(b, "J3      =", "J4 = \"1 kg*m^2\"\nJ3      ="),
            "mass.J4",
            Some("J4 ="),
        ),
        (
            "missing-field",
            edit(b, &format!("{M3}\n"), ""),
            "mass.m3",
            Some("[mass]"),
        ),
        (
            "wrong-unit",
            edit(b, r#""3.88 kg""#, r#""3.88 cm""#),
            "mass.m1",
            Some("3.88 cm"),
        ),
        (
            "text-for-number",
            edit(b, r#""0.05 kg*m^2""#, r#""heavy""#),
            "mass.J2",
            Some("\"heavy\""),
        ),
        (
            "min-gt-max",
            edit(
                b,
                r#"max           = { value = "1.5 cm""#,
                r#"max           = { value = "-2 cm""#,
            ),
            "actuators.rp1",
            Some("min           = { value = \"-1.5 cm\""),
        ),
        ("empty", String::new(), "empty", None),
        (
            "bare-number",
            edit(b, M1, "m1 = 3.88"),
            "mass.m1",
            Some("m1 = 3.88"),
        ),
        (
            "unknown-provenance",
            edit(
                b,
                M1,
                r#"m1 = { value = "3.88 kg", provenance = "guessed" }"#,
            ),
            "mass.m1.provenance",
            Some("guessed"),
        ),
        (
            "other-form",
            edit(b, "CD0       =", "KD0 = \"2.7165 kg/m\"\nCD0       ="),
            "hydrodynamics.KD0",
            Some("KD0 ="),
        ),
        (
            "rate-limit-ideal",
            edit(
                b,
                r#"max = { value = "60 deg""#,
                "rate_limit = \"100 deg/s\"\nmax = { value = \"60 deg\"",
            ),
            "actuators.tail.rate_limit",
            Some("rate_limit = \"100 deg/s\""),
        ),
        (
            "syntax",
            edit(b, "[mass]", "[mass"),
            "TOML syntax error",
            Some("[mass"),
        ),
        (
            "g-zero",
            edit(b, r#""9.8 m/s^2""#, r#""0 m/s^2""#),
            "environment.g",
            Some("0 m/s^2"),
        ),
        (
            "unknown-table",
            format!("{b}\n[wings]\nspan = \"0.3 m\"\n"),
            "wings",
            Some("[wings]"),
        ),
    ]
}

#[test]
fn malformed_files_exit_2_naming_the_field() {
    for (name, contents, field, needle) in cases() {
        let path = temp_file(name, &contents);
        let p = path.to_string_lossy().into_owned();
        for sub in ["check", "show"] {
            let out = glidefish(&["vehicle", sub, &p]);
            let stderr = text(&out.stderr);
            assert_eq!(
                out.status.code(),
                Some(2),
                "{name} ({sub}): exit code; stderr: {stderr}"
            );
            assert!(
                stderr.contains(field),
                "{name} ({sub}): stderr must name {field:?}: {stderr}"
            );
            assert!(
                stderr.contains(&p),
                "{name} ({sub}): stderr must name the file: {stderr}"
            );
            if let Some(needle) = needle {
                let line = line_of(&contents, needle);
                assert!(
                    stderr.contains(&format!("{p}:{line}:")),
                    "{name} ({sub}): stderr must give line {line}: {stderr}"
                );
            }
            assert!(!stderr.contains("panicked"), "{name} ({sub}): {stderr}");
            assert!(
                text(&out.stdout).is_empty(),
                "{name} ({sub}): nothing on stdout"
            );
        }
        remove(&path);
    }
}

#[test]
fn missing_file_is_bad_input_listing_builtins() {
    let missing = std::env::temp_dir().join(format!(
        "glidefish-no-such-vehicle-{}.toml",
        std::process::id()
    ));
    let p = missing.to_string_lossy().into_owned();
    for sub in ["check", "show"] {
        let out = glidefish(&["vehicle", sub, &p]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(&p), "{stderr}");
        assert!(
            stderr.contains("miniature-glider") && stderr.contains("grace"),
            "{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn non_utf8_file_is_bad_input() {
    let path = temp_file("binary", "");
    std::fs::write(&path, [0xff, 0xfe, 0x00, 0x9f, b'\n']).unwrap();
    let out = glidefish(&["vehicle", "check", &path.to_string_lossy()]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("UTF-8"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    remove(&path);
}

#[test]
fn list_shows_every_builtin_with_its_description() {
    let out = glidefish(&["vehicle", "list"]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = text(&out.stdout);
    for name in glidefish::vehicle::builtin::names() {
        let v = glidefish::vehicle::builtin::load(name).unwrap();
        let line = stdout
            .lines()
            .find(|l| l.starts_with(&format!("{name} ")))
            .unwrap_or_else(|| panic!("{name} not listed: {stdout}"));
        assert!(line.contains(&v.description), "{line}");
    }
}

#[test]
fn show_prints_fields_and_derived_coefficients() {
    let out = glidefish(&["vehicle", "show", "miniature-glider"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    // A field row: section, symbol, value as written, SI value, provenance, note.
    let m1 = stdout
        .lines()
        .find(|l| l.starts_with("mass ") && l.split_whitespace().nth(1) == Some("m1"))
        .unwrap_or_else(|| panic!("no m1 row: {stdout}"));
    assert!(
        m1.contains("3.88 kg") && m1.contains("printed") && m1.contains("Table 5.1"),
        "{m1}"
    );
    let tail = stdout
        .lines()
        .find(|l| l.starts_with("actuators.tail ") && l.contains(" max "))
        .unwrap_or_else(|| panic!("no tail max row: {stdout}"));
    assert!(
        tail.contains("60 deg") && tail.contains("1.0472 rad"),
        "{tail}"
    );
    // Derived dimensional coefficients: K_D0 = ½·1000·0.012·0.45275 = 2.7165 kg/m.
    assert!(
        stdout.contains("K_D0") && stdout.contains("2.7165 kg/m"),
        "{stdout}"
    );
    assert!(stdout.contains("cfd-unrounded"));
    // Columns are aligned: the symbol column starts at the same offset on every field row.
    let rows: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("mass ") && !l.starts_with("mass matrix"))
        .collect();
    assert_eq!(rows.len(), 12, "{rows:?}");
    let col = |l: &str| l.find(l.split_whitespace().nth(1).unwrap()).unwrap();
    assert!(rows.iter().all(|l| col(l) == col(rows[0])), "{rows:?}");
}

#[test]
fn show_and_check_accept_a_path() {
    let path = temp_file(
        "good",
        &edit(
            base(),
            "name = \"miniature-glider\"",
            "name = \"my-glider\"",
        ),
    );
    let p = path.to_string_lossy().into_owned();
    let out = glidefish(&["vehicle", "check", &p]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout).trim(), format!("ok: {p} (my-glider)"));
    let out = glidefish(&["vehicle", "show", &p]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("my-glider"));
    remove(&path);
}

#[test]
fn every_builtin_shows_and_checks() {
    for name in glidefish::vehicle::builtin::names() {
        let out = glidefish(&["vehicle", "show", name]);
        assert_eq!(out.status.code(), Some(0), "{name}: {}", text(&out.stderr));
        let out = glidefish(&["vehicle", "check", name]);
        assert_eq!(out.status.code(), Some(0), "{name}: {}", text(&out.stderr));
        assert_eq!(text(&out.stdout).trim(), format!("ok: {name} ({name})"));
    }
}
