import numpy as np
import pytest

import glidefish as gf


def test_spiral_of_table_5_2_and_its_record_is_the_cli_json(glider, cli):
    s = glider.spiral(m0="30g", r_p1="0.5cm", tail="45deg")
    assert s.stable and s.eigenvalues.dtype == np.complex128 and s.eigenvalues.shape == (8,)
    ref = cli("spiral", "--single", "--m0", "30g", "--rp1", "0.5cm", "--tail", "45deg", "--format", "json", json_out=True)
    d = s.to_dict()
    # the same library record: equal keys and equal values, every digit
    assert d == ref
    assert s.theta_deg == ref["theta_deg"] and s.V_m_s == ref["V_m_s"]
    assert np.array_equal(s.eigenvalues.real, [e["re"] for e in ref["eigenvalues"]])


def test_numbers_are_si_and_strings_carry_units(glider):
    a = glider.spiral(m0=0.03, r_p1=0.005, tail=np.deg2rad(45))
    b = glider.spiral(m0="30g", r_p1="5mm", tail="45deg")
    # np.deg2rad(45) and the unit parser's 45·π/180 may differ in the last bit: compare to 1e-9
    assert a.theta_deg == pytest.approx(b.theta_deg, abs=1e-9)


def test_inverse_spiral_and_glide_return_the_forward_controls(glider):
    s = glider.spiral(m0="25g", r_p1="0.3cm", tail="45deg")
    inv = glider.spiral(curvature=s.curvature_per_m, torsion=s.torsion_per_m, speed=s.V_m_s)
    # Newton tolerances 1e-10 on residuals: controls agree to 1e-7 relative
    assert inv.m0_kg == pytest.approx(0.025, rel=1e-7)
    assert inv.tail_deg == pytest.approx(45.0, rel=1e-7)
    g = glider.glide(m0="30g", r_p1="0.5cm")
    back = glider.glide(glide_angle=np.deg2rad(g.glide_angle_deg), speed=g.V_m_s)
    assert back.m0_kg == pytest.approx(0.03, rel=1e-7) and back.r_p1_m == pytest.approx(0.005, rel=1e-7)


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"m0": "30 furlongs", "r_p1": "0.5cm", "tail": "45deg"}, "m0"),
        ({"m0": "30g", "r_p1": "0.5kg", "tail": "45deg"}, "r_p1"),
        ({"m0": "30g", "r_p1": "0.5cm", "tail": "80deg"}, "tail"),
        ({"m0": "30g", "r_p1": "0.5cm"}, "tail is required"),
        ({"m0": "30g", "r_p1": "0.5cm", "tail": "45deg", "curvature": 1.0}, "not both"),
        ({"m0": [1, 2], "r_p1": "0.5cm", "tail": "45deg"}, "m0"),
        ({"m0": "30g", "r_p1": "0.5cm", "tail": "45deg", "damping": "lots"}, "damping"),
        ({"m0": "30g", "r_p1": "0.5cm", "tail": "45deg", "max_iterations": 0}, "max_iterations"),
    ],
)
def test_bad_input_is_a_value_error_naming_the_field(glider, kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        glider.spiral(**kwargs)


def test_a_failed_solve_is_a_solve_error_with_diagnostics(glider):
    with pytest.raises(gf.SolveError) as e:
        glider.spiral(m0="30g", r_p1="0.5cm", tail="45deg", damping="none", max_iterations=1)
    d = e.value.diagnostics
    assert d["kind"] == "all_starts_failed" and len(d["attempts"]) >= 1 and d["message"] == str(e.value)
