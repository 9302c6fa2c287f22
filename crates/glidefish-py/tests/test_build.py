"""The bindings' own workspace resolves the same nalgebra as the root workspace (one
nalgebra version across the tree)."""

import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[3]


def _versions(lock, name):
    text = lock.read_text()
    return sorted(set(re.findall(r'name = "%s"\nversion = "([^"]+)"' % re.escape(name), text)))


def test_one_nalgebra_version():
    root = _versions(ROOT / "Cargo.lock", "nalgebra")
    py = _versions(ROOT / "crates" / "glidefish-py" / "Cargo.lock", "nalgebra")
    assert root == py and len(root) == 1, (root, py)


def test_import_and_version():
    import glidefish

    assert glidefish.__version__ == "0.1.0"
    assert issubclass(glidefish.SolveError, RuntimeError)
