#!/usr/bin/env python3
"""Side-by-side: one 60 s trajectory of the miniature glider with glidefish and with scipy.

Runs the Rust example `trajectory_timing` (which prints the model parameters, the initial
state, its final state and its median time as JSON), integrates the *same* 13-state model
(quaternion attitude, eqs 3.2-3.14) with scipy.integrate.solve_ivp(RK45) at the same
tolerances, checks that both final states agree, and prints the time ratio.

    python3 bench/peer_simulate.py [--duration 60] [--rtol 1e-8] [--atol 1e-10] [--repeats 3]

Needs numpy and scipy (pip install numpy scipy) and cargo.
"""
import argparse
import json
import subprocess
import sys
import time

try:
    import numpy as np
    from scipy.integrate import solve_ivp
except ImportError as e:  # pragma: no cover
    sys.exit(f"skipped: {e}; pip install numpy scipy")


def make_rhs(p, xp=None):
    """The 13-state model as f(t, x); `xp` is the array module (numpy by default, or jax.numpy)."""
    xp = np if xp is None else xp
    m = np.array(p["m"]); j = np.array(p["j"]); g = p["g"]; mb = p["movable"]
    mw_rw = np.array(p["mw_rw"]) * g
    rpf = p["rp_fixed"]; h = p["hydro"]; kq = np.array(h["k_q"])
    m0, rp1, tail = p["controls"]

    def rhs(_t, x):
        q = x[3:7]; v = x[7:10]; w = x[10:13]
        qw, qx, qy, qz = q
        n = q @ q; s = 2.0 / n
        R = xp.array([
            [1 - s * (qy * qy + qz * qz), s * (qx * qy - qw * qz), s * (qx * qz + qw * qy)],
            [s * (qx * qy + qw * qz), 1 - s * (qx * qx + qz * qz), s * (qy * qz - qw * qx)],
            [s * (qx * qz - qw * qy), s * (qy * qz + qw * qx), 1 - s * (qx * qx + qy * qy)],
        ])
        k = R[2]
        V2 = v @ v; V = xp.sqrt(V2)
        a = xp.arctan2(v[2], v[0]); b = xp.arcsin(v[1] / V)
        D = V2 * (h["k_d0"] + h["k_d_alpha"] * a * a + h["k_d_delta"] * tail * tail)
        FS = V2 * (h["k_s_beta"] * b + h["k_s_delta"] * tail)
        L = V2 * (h["k_l0"] + h["k_l_alpha"] * a)
        M1 = V2 * (h["k_mr_beta"] * b + kq[0] * w[0])
        M2 = V2 * (h["k_m0"] + h["k_mp_alpha"] * a + kq[1] * w[1])
        M3 = V2 * (h["k_my_beta"] * b + kq[2] * w[2] + h["k_my_delta"] * tail)
        ca, sa, cb, sb = xp.cos(a), xp.sin(a), xp.cos(b), xp.sin(b)
        Rbv = xp.array([[ca * cb, -ca * sb, -sa], [sb, cb, 0.0], [sa * cb, -sa * sb, ca]])
        F = Rbv @ xp.array([-D, FS, -L]); T = Rbv @ xp.array([M1, M2, M3])
        mv = m * v; jw = j * w
        vd = (xp.cross(mv, w) + m0 * g * k + F) / m
        rp = xp.array([rp1, rpf[0], rpf[1]]) * mb * g
        wd = (xp.cross(jw, w) + xp.cross(mv, v) + T + xp.cross(mw_rw, k) + xp.cross(rp, k)) / j
        qd = 0.5 * xp.array([
            -(qx * w[0] + qy * w[1] + qz * w[2]),
            qw * w[0] + qy * w[2] - qz * w[1],
            qw * w[1] + qz * w[0] - qx * w[2],
            qw * w[2] + qx * w[1] - qy * w[0],
        ])
        return xp.concatenate([R @ v, qd, vd, wd])

    return rhs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", type=float, default=1e-10)
    ap.add_argument("--repeats", type=int, default=3, help="scipy repeats (best is kept)")
    ap.add_argument("--rust-repeats", type=int, default=200)
    a = ap.parse_args()
    cmd = ["cargo", "run", "--release", "-q", "-p", "glidefish", "--example", "trajectory_timing", "--",
           str(a.duration), str(a.rtol), str(a.atol), str(a.rust_repeats)]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    p = json.loads(out)
    rhs = make_rhs(p)
    x0 = np.array(p["x0"])
    best = float("inf")
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, a.duration), x0, method="RK45", rtol=a.rtol, atol=a.atol)
        best = min(best, time.perf_counter() - t0)
    xf = sol.y[:, -1]
    xr = np.array(p["x_final"])
    xf[3:7] /= np.linalg.norm(xf[3:7])
    diff = np.max(np.abs(xf - xr))
    print(f"trajectory: miniature-glider, {a.duration:g} s, m0=30 g, r_p1=0.5 cm, tail=45 deg, rtol={a.rtol:g}, atol={a.atol:g}")
    print(f"glidefish (Rust, DOPRI5): median {p['median_s']*1e3:9.3f} ms over {p['repeats']} runs; "
          f"{p['accepted']} steps, {p['evaluations']} field evaluations")
    print(f"scipy solve_ivp RK45:     best   {best*1e3:9.3f} ms over {a.repeats} runs; "
          f"{sol.t.size - 1} steps, {sol.nfev} field evaluations")
    print(f"max |final state difference| = {diff:.2e}")
    print(f"speed-up: {best / p['median_s']:.0f}x")
    if diff > 1e-4:
        sys.exit("the two final states disagree: the models differ")


if __name__ == "__main__":
    main()
