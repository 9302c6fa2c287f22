"""Shared fixtures: the built-in vehicle, and the CLI binary for side-by-side checks (found at
$GLIDEFISH_BIN, else target/release/glidefish of the repository; the tests that need it skip
with the reason when it is missing)."""

import json
import os
import pathlib
import subprocess

import pytest

import glidefish as gf

REPO = pathlib.Path(__file__).resolve().parents[3]


def _cli_path():
    env = os.environ.get("GLIDEFISH_BIN")
    candidates = [pathlib.Path(env)] if env else []
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        candidates.append(pathlib.Path(target) / "release" / "glidefish")
    candidates.append(REPO / "target" / "release" / "glidefish")
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return c
    return None


@pytest.fixture(scope="session")
def cli():
    path = _cli_path()
    if path is None:
        pytest.skip("the glidefish CLI binary is not built (cargo build --release -p glidefish-cli, or set GLIDEFISH_BIN)")

    def run(*args, json_out=False):
        p = subprocess.run([str(path), *args], capture_output=True, text=True, timeout=600)
        assert p.returncode == 0, f"glidefish {' '.join(args)} exited {p.returncode}: {p.stderr}"
        return json.loads(p.stdout) if json_out else p.stdout

    return run


@pytest.fixture(scope="session")
def glider():
    return gf.Vehicle.builtin("miniature-glider")
