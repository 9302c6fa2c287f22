import numpy as np
import pytest

import glidefish as gf


def test_field_and_exact_jacobian_against_central_differences(glider):
    m = glider.model()
    x = gf.Model.state([0, 0, 1], -0.2, -0.5, 0.1, [0.3, 0.01, 0.02], [0.01, -0.02, 0.1])
    u = [0.03, 0.005, np.deg2rad(45)]
    f = m.field(x, u)
    assert f.shape == (13,)
    A, B = m.jacobian(x, u)
    assert A.shape == (13, 13) and B.shape == (13, 3)
    h = 1e-6
    for j in range(13):
        e = np.zeros(13)
        e[j] = h
        fd = (m.field(x + e, u) - m.field(x - e, u)) / (2 * h)
        # central differences: truncation O(h²) and rounding O(1e-16/h) ≈ 1e-9 on O(1) entries
        assert np.allclose(A[:, j], fd, atol=1e-7, rtol=1e-6), j
    with pytest.raises(ValueError, match=r"x: expected an array of shape \(13,\)"):
        m.field(x[:12], u)
    with pytest.raises(ValueError, match=r"x\[3:7\]: the quaternion"):
        m.field(np.zeros(13), u)
    with pytest.raises(ValueError, match=r"u: expected an array of shape \(3,\)"):
        m.jacobian(x, [0.03, 0.005])


def test_care_of_the_double_integrator():
    r = gf.lti.care([[0, 1], [0, 0]], [[0], [1]], np.eye(2), [[1]])
    s3 = np.sqrt(3)
    # P = [√3 1; 1 √3] exactly; the solver's relative residual is below 1e-14
    assert np.allclose(r["P"], [[s3, 1], [1, s3]], atol=1e-12) and np.allclose(r["K"], [[1, s3]], atol=1e-12)
    assert (r["closed_loop_eigenvalues"].real < 0).all()
    with pytest.raises(ValueError, match="B|dimension|rows"):
        gf.lti.care([[0, 1], [0, 0]], [[0], [1], [2]], np.eye(2), [[1]])
    with pytest.raises(ValueError, match="A: expected a 2-D"):
        gf.lti.care([0, 1], [[0], [1]], np.eye(2), [[1]])


def test_chapter_6_controllers_and_observer_step():
    p = gf.control.PassivityController(k_c=1.0)
    v_e, theta_ge, _ = p.equilibrium
    # at the equilibrium the passive output is zero, so the command is zero
    assert p.step(v_e, theta_ge, 0.0) == pytest.approx(0.0, abs=1e-12)
    assert p.step(v_e, theta_ge + 0.1, 0.02) != 0.0
    pi = gf.control.PiController(reference="-30deg", k_p=0.5, k_i=0.1)
    u0 = pi.step(0.3, np.deg2rad(-20), 0.0)
    assert u0 == pytest.approx(0.5 * np.deg2rad(-10), abs=1e-12)
    pi.step(0.3, np.deg2rad(-20), 1.0)
    # the integrator integrates e = θ_g − θ_ref = +10° over the 1 s step
    assert pi.integral == pytest.approx(np.deg2rad(10) * 1.0, abs=1e-12)
    o = gf.control.Observer()
    x0 = o.estimate.copy()
    o.step(0.0, x0[1] + x0[2], 0.0)
    x1 = o.step(0.02, x0[1] + x0[2] + 0.05, 0.0)
    assert x1.shape == (4,) and not np.array_equal(x0, x1) and o.gain.shape == (4,)
    with pytest.raises(ValueError, match="observer time"):
        o.step(0.01, 0.0, 0.0)
    with pytest.raises(ValueError, match="k_c"):
        gf.control.PassivityController(k_c=-1.0)
