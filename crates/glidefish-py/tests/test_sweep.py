import numpy as np
import pytest

import glidefish as gf


def test_grid_and_broadcast_sweeps_agree_with_single_solves(glider):
    g = gf.sweep_spiral(glider, "20g..30g:10g", "0.3cm,0.5cm", "40deg..50deg:5deg", grid=True)
    assert g["theta_deg"].shape == (2, 2, 3) and g["converged"].all()
    s = glider.spiral(m0="30g", r_p1="0.5cm", tail="45deg")
    # a sweep point is continued from its neighbour: the same root to Newton's tolerance
    assert g["theta_deg"][1, 1, 1] == pytest.approx(s.theta_deg, abs=1e-8)
    b = gf.sweep_spiral(glider, np.array([[0.02], [0.03]]), np.array([0.003, 0.005]), "45deg")
    assert b["theta_deg"].shape == (2, 2)
    assert b["theta_deg"][1, 1] == pytest.approx(s.theta_deg, abs=1e-8)
    assert b["m0_kg"][1, 0] == 0.03 and b["r_p1_m"][1, 0] == 0.003


def test_as_frame_and_glides(glider):
    df = gf.sweep_glide(glider, "10g..40g:10g", "0.5cm", grid=True, as_frame=True)
    assert list(df["m0_kg"]) == pytest.approx([0.01, 0.02, 0.03, 0.04], abs=1e-15)
    assert df["converged"].all()


def test_a_grid_sweep_is_the_library_grid_in_c_order(glider):
    m0 = np.array([0.02, 0.03, 0.04])
    tail = np.deg2rad([30.0, 45.0])
    g = gf.sweep_spiral(glider, m0, 0.005, tail, grid=True)
    for i in range(3):
        for k in range(2):
            assert g["m0_kg"][i, 0, k] == m0[i] and g["tail_rad"][i, 0, k] == tail[k]


@pytest.mark.parametrize(
    "args, kw, needle",
    [
        ((np.zeros(3) + 0.02, np.zeros(4) + 0.005, 0.7), {}, "cannot be broadcast"),
        ((np.full((2, 2), 0.02), 0.005, 0.7), {"grid": True}, "m0: a Cartesian sweep takes 1-D"),
        (("10g..40g", 0.005, 0.7), {}, "m0"),
        ((0.02, "5 kg", 0.7), {}, "r_p1"),
        ((0.02, 0.005, [0.7, np.nan]), {}, "tail: element 1"),
        ((0.02, 0.005, np.deg2rad(85)), {}, "tail"),
        ((0.02, 0.005, []), {}, "tail: no values"),
    ],
)
def test_bad_arrays_are_value_errors_naming_the_field(glider, args, kw, needle):
    with pytest.raises(ValueError, match=needle):
        gf.sweep_spiral(glider, *args, **kw)


def test_the_repair_step_is_the_sequential_continuation(glider):
    # _spiral_repair solves the predecessor chain again and continues from its last solution:
    # within one chain that is exactly what the sequential sweep does first, so every digit agrees
    m0 = np.linspace(0.02, 0.03, 40)
    tail = np.deg2rad(np.linspace(40, 50, 40))
    one = gf.sweep_spiral(glider, m0, 0.005, tail)
    rep = gf._glidefish._spiral_repair(glider, m0[:30], np.full(30, 0.005), tail[:30], m0[30:33], np.full(3, 0.005), tail[30:33])
    for k in one:
        if k != "error":
            assert np.array_equal(one[k][30:33], rep[k], equal_nan=True), k


def test_the_dask_repair_pass_fills_a_failed_chain_start(glider):
    import glidefish.dask as gd

    n = gd.CHAIN + 4
    m0 = np.linspace(0.02, 0.03, n)
    tail = np.deg2rad(np.linspace(40, 50, n))
    d = gf.sweep_spiral(glider, m0, 0.005, tail)
    want = gf._glidefish._spiral_repair(glider, m0[: gd.CHAIN], np.full(gd.CHAIN, 0.005), tail[: gd.CHAIN], m0[gd.CHAIN : gd.CHAIN + 2], np.full(2, 0.005), tail[gd.CHAIN : gd.CHAIN + 2])
    for k in d:
        if d[k].dtype == float and k not in ("m0_kg", "r_p1_m", "tail_rad"):
            d[k][gd.CHAIN : gd.CHAIN + 2] = np.nan
    d["converged"][gd.CHAIN : gd.CHAIN + 2] = False
    gd._repair(glider, d, {})
    assert d["converged"][gd.CHAIN : gd.CHAIN + 2].all()
    assert np.array_equal(d["theta_deg"][gd.CHAIN : gd.CHAIN + 2], want["theta_deg"])
