//! Shared by the Python oracle tests: whether python3 with the needed packages is there.

use std::process::Command;

/// Why `python3 -c "import <imports>"` cannot run, if it cannot (`imports` e.g.
/// `"numpy, scipy.linalg"`). The oracle tests print this and skip.
pub fn python_unavailable(imports: &str) -> Option<String> {
    match Command::new("python3").args(["-c", &format!("import {imports}")]).output() {
        Err(e) => Some(format!("python3 not found ({e})")),
        Ok(o) if !o.status.success() => Some(format!(
            "python3 cannot import {imports} ({})",
            String::from_utf8_lossy(&o.stderr).trim().lines().last().unwrap_or("")
        )),
        Ok(_) => None,
    }
}
