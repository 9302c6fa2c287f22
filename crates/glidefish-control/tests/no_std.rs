//! The crate builds without std: `no_std_check/` is a `#![no_std]` static library with its
//! own `#[panic_handler]` that uses the crate without features. If anything pulled std in, its
//! panic handler would clash with that one and the build would fail.

use std::path::Path;
use std::process::Command;

#[test]
fn builds_as_a_no_std_static_library_without_features() {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("no_std_check/Cargo.toml");
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("no_std_check");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["build", "--offline", "--locked", "--manifest-path"])
        .arg(&manifest)
        .arg("--target-dir")
        .arg(&target)
        // the outer build's settings are not this one's
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_BUILD_TARGET")
        .output()
        .expect("cargo runs");
    assert!(out.status.success(), "the no_std build failed:\n{}", String::from_utf8_lossy(&out.stderr));
    let lib = target.join("debug/libglidefish_control_no_std_check.a");
    assert!(lib.exists(), "{} was not written", lib.display());
}
