//! The repository works on its own: no source, test or CI file reads data from outside it
//! (the dissertation's tables are in `crates/glidefish/data/dissertation/`, embedded by
//! `glidefish::reference`), and everything the library includes with `include_str!` lies
//! inside the library crate (so that `cargo package` works).

use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if matches!(p.extension().and_then(|x| x.to_str()), Some("rs" | "toml" | "sh")) || p.ends_with(".ci/run") {
            out.push(p);
        }
    }
}

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn no_file_names_the_outside_reference_folder() {
    let root = crate_dir().join("../..");
    let mut all = Vec::new();
    files(&root.join("crates"), &mut all);
    let ci = root.join(".ci");
    if ci.is_dir() {
        files(&ci, &mut all);
    }
    assert!(all.len() > 20, "found only {} files", all.len());
    // spelled in two pieces so that this file does not name it
    let needle = concat!("shared", "/reference");
    let offenders: Vec<String> = all
        .iter()
        .filter(|p| std::fs::read_to_string(p).is_ok_and(|t| t.contains(needle)))
        .map(|p| p.display().to_string())
        .collect();
    assert!(offenders.is_empty(), "files that read the tables from outside the repository: {offenders:?}");
}

#[test]
fn library_includes_stay_inside_the_crate() {
    let krate = crate_dir().canonicalize().unwrap();
    let mut src = Vec::new();
    files(&krate.join("src"), &mut src);
    let mut n = 0;
    for p in src.iter().filter(|p| p.extension().is_some_and(|x| x == "rs")) {
        let text = std::fs::read_to_string(p).unwrap();
        for (i, _) in text.match_indices("include_str!(") {
            // a doctest-only include (the README's example) is not compiled by `cargo package`
            if text[..i].rsplit_once("#[cfg(doctest)]").is_some_and(|(_, between)| between.lines().count() <= 2) {
                continue;
            }
            let rest = &text[i + "include_str!(".len()..];
            // include_str!("path") and include_str!(concat!("dir/", $file)): check the literal prefix
            let Some(start) = rest.find('"') else { continue };
            let lit = &rest[start + 1..];
            let Some(end) = lit.find('"') else { continue };
            let rel = &lit[..end];
            let base = p.parent().unwrap().join(rel);
            let resolved = if base.exists() { base.canonicalize().unwrap() } else { base.parent().unwrap().canonicalize().unwrap() };
            assert!(resolved.starts_with(&krate), "{}: include_str!(\"{rel}\") leaves the crate ({})", p.display(), resolved.display());
            n += 1;
        }
    }
    assert!(n >= 7, "expected the vehicle files and the tables among the includes, found {n}");
}
