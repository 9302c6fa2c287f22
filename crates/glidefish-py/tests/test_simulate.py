import csv

import numpy as np
import pytest

import glidefish as gf


def _read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    return {h: np.array([float(r[i]) if r[i] != "" else np.nan for r in body]) for i, h in enumerate(head)}


def test_simulate_equals_the_cli_csv_column_for_column(cli, tmp_path):
    out = tmp_path / "run.csv"
    cli("simulate", "--vehicle", "miniature-glider", "--m0", "30g", "--rp1", "0.5cm", "--tail", "45deg", "--duration", "20s", "--out", str(out), "--quiet")
    ref = _read_csv(out)
    d = gf.simulate("miniature-glider", m0="30g", r_p1="0.5cm", tail="45deg", duration="20s")
    assert list(ref) == list(gf.CSV_COLUMNS) == list(d)
    for k in ref:
        # the CSV holds shortest round-trip decimals: parsing gives the same doubles
        assert np.array_equal(ref[k], d[k]), k


def test_schedules_scenarios_stop_rules_and_summary(tmp_path):
    d, s = gf.simulate(tail=[("0s", "0deg"), ("10s", "45deg")], duration="20s", sample="0.5s", depth_limit="2m", summary=True)
    assert d["tail_cmd_deg"][0] == 0.0 and d["t_s"][1] == 0.5
    assert s["stop"] != "Duration" or d["z_m"][-1] < 2.0
    text = 'duration = "5s"\n[controls]\nm0 = "30g"\nr_p1 = "0.5cm"\ntail = "45deg"\n'
    a = gf.simulate(scenario_text=text)
    p = tmp_path / "s.toml"
    p.write_text(text)
    b = gf.simulate(scenario=str(p), as_frame=True)
    assert a["t_s"][-1] == 5.0 and np.array_equal(a["theta_deg"], b["theta_deg"].to_numpy())


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"duration": "-1s"}, "duration"),
        ({"duration": "5m"}, "duration"),
        ({"tail": "70deg"}, "tail"),
        ({"m0": [("0s", "30g"), ("1s",)]}, r"m0\[1\]"),
        ({"rtol": 10.0}, "rtol"),
        ({"depth_limit": "-1m"}, "depth_limit"),
        ({"scenario_text": "[controls]\nm0 = 3\n"}, "m0"),
    ],
)
def test_bad_simulation_input_is_a_value_error(kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        gf.simulate(**kwargs)
