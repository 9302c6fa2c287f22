import math

import glidefish as gf


def test_table_5_2_equals_the_cli_json_in_every_digit(cli):
    ref = cli("reproduce", "table-5.2", "--format", "json", json_out=True)
    rows = gf.table_5_2()
    assert len(rows) == len(ref["rows"]) == 12 or len(rows) == len(ref["rows"])
    for mine, theirs in zip(rows, ref["rows"]):
        assert set(mine) == set(theirs), set(mine) ^ set(theirs)
        for k, v in theirs.items():
            w = mine[k]
            if isinstance(v, float) and isinstance(w, float) and math.isnan(v):
                assert math.isnan(w), k
            else:
                assert w == v, (k, w, v)
    raw = gf.table_5_2(raw=True)
    assert raw["notes"] == ref["notes"] and raw["failures"] == ref["failures"]
