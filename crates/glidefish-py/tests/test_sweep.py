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
