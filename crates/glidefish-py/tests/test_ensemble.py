import csv

import numpy as np
import pytest

import glidefish as gf

VARY = {"phi": "-60deg..60deg:4", "theta": "-60deg..20deg:3"}
SHORT = {"max_time": "40s"}  # short trajectories keep the test quick; some starts then time out


def _read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_basin_equals_the_cli_csv_row_for_row(cli, tmp_path):
    out = tmp_path / "basin.csv"
    cli("basin", "--vary", "phi=-60deg..60deg:4", "--vary", "theta=-60deg..20deg:3", "--max-time", "40s", "--out", str(out), "--quiet")
    head, rows = _read_csv(out)
    d = gf.basin(vary=VARY, **SHORT)
    assert list(d) == head and len(rows) == 12
    for j, k in enumerate(head):
        ref = np.array([float(r[j]) if r[j] != "" else np.nan for r in rows])
        assert np.array_equal(ref, d[k].astype(float), equal_nan=True), k


def test_ranges_are_the_rows_of_the_whole_map_and_progress_is_reported():
    whole = gf.basin(vary=VARY, **SHORT)
    calls = []
    parts = [gf.basin(vary=VARY, start=a, stop=b, block=2, progress=lambda done, total: calls.append((done, total)), **SHORT) for a, b in [(0, 5), (5, 12)]]
    for k in whole:
        assert np.array_equal(whole[k], np.concatenate([p[k] for p in parts]), equal_nan=True), k
    assert calls[:3] == [(2, 5), (4, 5), (5, 5)] and calls[-1] == (12, 12)
    assert whole["index"].dtype == np.int64 and set(np.unique(whole["ending"])) <= {0, 1, 2}


def test_an_exception_in_the_callback_stops_the_run():
    def stop(done, total):
        raise KeyboardInterrupt if False else RuntimeError(f"stop at {done}")

    with pytest.raises(RuntimeError, match="stop at 2"):
        gf.basin(vary=VARY, block=2, progress=stop, **SHORT)


def test_newton_region_columns_and_target():
    d = gf.newton_region(vary={"phi": "-30deg..10deg:3", "V": "0.2m/s..0.4m/s:2"})
    assert d["plain_outcome"].shape == (6,) and "damped_iterations" in d
    # the dissertation's guess (φ = −10°, V = 0.3 m/s) is not on this grid, but the middle
    # column of φ with the nearest speeds converges to the target under the trust region
    assert (d["damped_outcome"] == 0).any()


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"vary": {"chi": "0deg..1deg:2"}}, "chi"),
        ({"vary": {}}, "one to three"),
        ({"vary": {"phi": "0..1:2"}}, "phi"),
        ({"vary": {"phi": np.zeros((2, 2))}}, "shape"),
        ({"vary": {"phi": "0deg..1deg:2"}, "max_time": "0s"}, "max_time"),
        ({"vary": {"phi": "0deg..1deg:2"}, "band": ("1deg", "0.1m/s")}, "band"),
        ({"vary": {"phi": "0deg..1deg:2"}, "start": 3}, "start"),
        ({"vary": {"phi": "0deg..1deg:2"}, "m0": "90g"}, "m0"),
    ],
)
def test_bad_ensemble_input_is_a_value_error(kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        gf.basin(**kwargs)
