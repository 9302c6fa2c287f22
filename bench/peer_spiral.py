#!/usr/bin/env python3
"""Side-by-side: steady spirals of the miniature glider with glidefish and with scipy fsolve.

Runs the Rust example `spiral_timing` (which prints the model parameters, the default guess,
its solutions, its median time per solve and a timed 1,000-point sweep as JSON), solves the
*same* six steady-spiral equations with scipy.optimize.fsolve, checks that both solutions
agree, and prints the time ratios.

The equations: the model's accelerations (v-dot, omega-dot) of eqs (3.4)-(3.14) evaluated on
the spiral ansatz (eqs 5.1, 5.3, 5.4)

    k = (-sin th, sin ph cos th, cos ph cos th),  v = V (cos a cos b, sin b, sin a cos b),
    omega = w3 k,          unknowns x = (th, ph, w3, V, a, b),

exactly as crates/glidefish/src/equilibrium/spiral.rs (`ansatz`, `SpiralEquations`). Two
Python versions of the residual are timed: `numpy` (3-vectors as numpy arrays, in the style of
peer_simulate.py `make_rhs`, against whose v-dot, omega-dot both are cross-checked, but with
an explicit cross product instead of np.cross, whose overhead would dominate) and `math`
(plain floats and the math module: the fastest Python we could write, so that the ratio is
not flattered by numpy's per-call overhead on tiny arrays). fsolve (MINPACK hybrd) uses its
own forward-difference Jacobian, as fsolve does by default.

    python3 bench/peer_spiral.py [--repeats 300] [--rust-repeats 2000] [--row-repeats 20]
                                 [--sweep-repeats 3] [--rust-sweep-repeats 5] [--no-sweep]
                                 [--table PATH]

Parts: (1) one solve from the dissertation's default guess at (30 g, 0.5 cm, 45 deg) and
(25 g, 0.3 cm, 45 deg), both ways, agreement and ratio; (2) every row of Table 5.2 solved both
ways from the default guess, compared with the table; (3) the 1,000-point sweep
(m0 10-40 g x tail 30-55 deg, 25 x 40 grid, r_p1 = 0.5 cm, serpentine order, warm starts from
the previous point) both ways, agreement and ratio.

Needs numpy and scipy (pip install numpy scipy) and cargo; without them it prints
"skipped: ..." and exits 0.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time

try:
    import numpy as np
    from scipy.optimize import fsolve
except ImportError as e:  # pragma: no cover
    print(f"skipped: {e}; pip install numpy scipy")
    sys.exit(0)

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DEG = math.pi / 180.0
# test tolerances of crates/glidefish/tests/spiral.rs against the table (theta, phi in deg,
# w3 rad/s, V m/s, alpha, beta in deg)
TABLE_TOL = [0.15, 0.15, 0.002, 0.002, 0.03, 0.05]


def cross(a, b):
    # np.cross is general (broadcasting, axis handling) and costs ~20-50 us per call on
    # 3-vectors, which would dominate the residual; this is the same product.
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def make_residual_numpy(p, controls):
    """The six steady-spiral equations, numpy 3-vectors (as peer_simulate.make_rhs)."""
    m = np.array(p["m"]); j = np.array(p["j"]); g = p["g"]; mb = p["movable"]
    mw_rw = np.array(p["mw_rw"]) * g
    rpf = p["rp_fixed"]; h = p["hydro"]; kq = np.array(h["k_q"])
    m0, rp1, tail = controls
    rp = np.array([rp1, rpf[0], rpf[1]]) * mb * g

    def f(x):
        th, ph, w3, vs, al, be = x
        st, ct, sf, cf = np.sin(th), np.cos(th), np.sin(ph), np.cos(ph)
        k = np.array([-st, sf * ct, cf * ct])                                     # (5.1)
        v = vs * np.array([np.cos(al) * np.cos(be), np.sin(be), np.sin(al) * np.cos(be)])  # (5.4)
        w = w3 * k                                                                 # (5.3)
        # the model: flow angles from the body velocity, (3.6)-(3.14), (3.4)-(3.5)
        V2 = v @ v; V = np.sqrt(V2)
        a = np.arctan2(v[2], v[0]); b = np.arcsin(v[1] / V)
        D = V2 * (h["k_d0"] + h["k_d_alpha"] * a * a + h["k_d_delta"] * tail * tail)
        FS = V2 * (h["k_s_beta"] * b + h["k_s_delta"] * tail)
        L = V2 * (h["k_l0"] + h["k_l_alpha"] * a)
        M1 = V2 * (h["k_mr_beta"] * b + kq[0] * w[0])
        M2 = V2 * (h["k_m0"] + h["k_mp_alpha"] * a + kq[1] * w[1])
        M3 = V2 * (h["k_my_beta"] * b + kq[2] * w[2] + h["k_my_delta"] * tail)
        ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
        Rbv = np.array([[ca * cb, -ca * sb, -sa], [sb, cb, 0.0], [sa * cb, -sa * sb, ca]])
        F = Rbv @ np.array([-D, FS, -L]); T = Rbv @ np.array([M1, M2, M3])
        mv = m * v; jw = j * w
        vd = (cross(mv, w) + m0 * g * k + F) / m
        wd = (cross(jw, w) + cross(mv, v) + T + cross(mw_rw, k) + cross(rp, k)) / j
        return np.concatenate([vd, wd])

    return f


def make_residual_math(p, controls):
    """The same equations on plain floats (math module), written out component by component."""
    m1, m2, m3 = p["m"]; j1, j2, j3 = p["j"]; g = p["g"]; mb = p["movable"]
    rw1, rw2, rw3 = (c * g for c in p["mw_rw"])
    h = p["hydro"]; kq1, kq2, kq3 = h["k_q"]
    m0, rp1, tail = controls
    rp1g, rp2g, rp3g = rp1 * mb * g, p["rp_fixed"][0] * mb * g, p["rp_fixed"][1] * mb * g
    kd0, kda, kdd = h["k_d0"], h["k_d_alpha"], h["k_d_delta"]
    ksb, ksd, kl0, kla = h["k_s_beta"], h["k_s_delta"], h["k_l0"], h["k_l_alpha"]
    kmr, km0, kmp, kmy, kmyd = h["k_mr_beta"], h["k_m0"], h["k_mp_alpha"], h["k_my_beta"], h["k_my_delta"]
    sin, cos, sqrt, atan2, asin = math.sin, math.cos, math.sqrt, math.atan2, math.asin
    mg = m0 * g

    def f(x):
        th, ph, w3, vs, al, be = x
        st, ct, sf, cf = sin(th), cos(th), sin(ph), cos(ph)
        k1, k2, k3 = -st, sf * ct, cf * ct
        cal, cbe = cos(al), cos(be)
        v1, v2, v3 = vs * cal * cbe, vs * sin(be), vs * sin(al) * cbe
        w1, w2, w3_ = w3 * k1, w3 * k2, w3 * k3
        V2 = v1 * v1 + v2 * v2 + v3 * v3; V = sqrt(V2); vxz = sqrt(v1 * v1 + v3 * v3)
        a = atan2(v3, v1); b = asin(v2 / V)
        sa, ca, sb, cb = v3 / vxz, v1 / vxz, v2 / V, vxz / V
        D = V2 * (kd0 + kda * a * a + kdd * tail * tail)
        FS = V2 * (ksb * b + ksd * tail)
        L = V2 * (kl0 + kla * a)
        M1 = V2 * (kmr * b + kq1 * w1)
        M2 = V2 * (km0 + kmp * a + kq2 * w2)
        M3 = V2 * (kmy * b + kq3 * w3_ + kmyd * tail)
        # R_bv (3.6) applied to (-D, FS, -L) and (M1, M2, M3)
        F1 = -ca * cb * D - ca * sb * FS + sa * L
        F2 = -sb * D + cb * FS
        F3 = -sa * cb * D - sa * sb * FS - ca * L
        T1 = ca * cb * M1 - ca * sb * M2 - sa * M3
        T2 = sb * M1 + cb * M2
        T3 = sa * cb * M1 - sa * sb * M2 + ca * M3
        p1, p2, p3 = m1 * v1, m2 * v2, m3 * v3
        q1, q2, q3 = j1 * w1, j2 * w2, j3 * w3_
        return [
            (p2 * w3_ - p3 * w2 + mg * k1 + F1) / m1,
            (p3 * w1 - p1 * w3_ + mg * k2 + F2) / m2,
            (p1 * w2 - p2 * w1 + mg * k3 + F3) / m3,
            (q2 * w3_ - q3 * w2 + p2 * v3 - p3 * v2 + T1 + rw2 * k3 - rw3 * k2 + rp2g * k3 - rp3g * k2) / j1,
            (q3 * w1 - q1 * w3_ + p3 * v1 - p1 * v3 + T2 + rw3 * k1 - rw1 * k3 + rp3g * k1 - rp1g * k3) / j2,
            (q1 * w2 - q2 * w1 + p1 * v2 - p2 * v1 + T3 + rw1 * k2 - rw2 * k1 + rp1g * k2 - rp2g * k1) / j3,
        ]

    return f


RESIDUALS = {"numpy": make_residual_numpy, "math": make_residual_math}


def wrap(a):
    x = math.fmod(a, 2.0 * math.pi)
    if x > math.pi:
        x -= 2.0 * math.pi
    elif x <= -math.pi:
        x += 2.0 * math.pi
    return x


def normalise(x):
    """Canonical representative, as spiral.rs `normalise_state`."""
    x = [float(v) for v in x]
    if x[3] < 0.0:
        x[3] = -x[3]; x[4] += math.pi; x[5] = -x[5]
    x[0] = wrap(x[0])
    if x[0] > math.pi / 2 or x[0] < -math.pi / 2:
        x[0] = wrap(math.pi - x[0]); x[1] += math.pi
    x[1] = wrap(x[1]); x[4] = wrap(x[4]); x[5] = wrap(x[5])
    return x


def physical(x):
    return x[3] > 1e-6 and abs(x[4]) <= 45 * DEG and abs(x[5]) <= 45 * DEG


def scipy_solve(f, x0):
    """fsolve at xtol=1e-12; returns (normalised x or None, nfev, why)."""
    x, info, ier, msg = fsolve(f, x0, xtol=1e-12, full_output=True)
    res = max(abs(v) for v in f(x))
    if ier != 1:
        return None, info["nfev"], f"fsolve ier={ier}: {' '.join(msg.split())} (|f|={res:.1e})"
    if res > 1e-9:
        return None, info["nfev"], f"fsolve stopped at |f|={res:.1e}"
    xn = normalise(x)
    if not physical(xn):
        return None, info["nfev"], f"non-physical root V={xn[3]:.3g}, a={xn[4]/DEG:.1f} deg, b={xn[5]/DEG:.1f} deg"
    return xn, info["nfev"], "ok"


def median_time(fn, n):
    t = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    t.sort()
    return t[len(t) // 2]


def read_table(path):
    rows = []
    with open(path) as fh:
        for line in fh:
            if line.startswith("#") or line.startswith("m0_g") or not line.strip():
                continue
            rows.append([float(v) for v in line.split(",")])
    return rows


def lin(lo, hi, n, i):
    return lo + (hi - lo) * i / (n - 1)


def scipy_sweep(p, sw, residual):
    m0lo, m0hi, ni = sw["m0"]; tlo, thi, nj = sw["tail"]; ni, nj = int(ni), int(nj)
    xs = [[math.nan] * 6 for _ in range(ni * nj)]
    prev = None; fallbacks = 0; failed = 0; nfev = 0
    guess = p["guess"]
    for i in range(ni):
        for jj in range(nj):
            j = jj if i % 2 == 0 else nj - 1 - jj
            f = residual(p, (lin(m0lo, m0hi, ni, i), sw["rp1"], lin(tlo, thi, nj, j)))
            x = None
            if prev is not None:
                x, n, _ = scipy_solve(f, prev); nfev += n
                if x is None:
                    fallbacks += 1
            if x is None:
                x, n, _ = scipy_solve(f, guess); nfev += n
            if x is None:
                failed += 1
            else:
                xs[i * nj + j] = x
                prev = x
    return xs, fallbacks, failed, nfev


def fmt_x(x):
    return "(" + ", ".join([f"{x[0]/DEG:8.4f}", f"{x[1]/DEG:8.4f}", f"{x[2]:.5f}", f"{x[3]:.5f}",
                            f"{x[4]/DEG:8.4f}", f"{x[5]/DEG:7.4f}"]) + ")"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=300, help="scipy single-solve repeats (median is kept)")
    ap.add_argument("--rust-repeats", type=int, default=2000)
    ap.add_argument("--sweep-repeats", type=int, default=3, help="scipy sweep repeats (median is kept)")
    ap.add_argument("--rust-sweep-repeats", type=int, default=5)
    ap.add_argument("--row-repeats", type=int, default=20, help="scipy repeats per Table 5.2 row")
    ap.add_argument("--no-sweep", action="store_true", help="skip the scipy sweep (the slow part)")
    ap.add_argument("--table", default=os.path.join(REPO, "..", "shared", "reference", "table_5_2_steady_spiral.csv"))
    a = ap.parse_args()
    if shutil.which("cargo") is None:
        print("skipped: cargo not found")
        return
    table = read_table(a.table) if os.path.exists(a.table) else None
    rows_arg = ";".join(f"{r[0]:g},{r[1]:g},{r[2]:g}" for r in table) if table else ""
    cmd = ["cargo", "run", "--release", "-q", "-p", "glidefish", "--example", "spiral_timing", "--",
           str(a.rust_repeats), str(a.rust_sweep_repeats), rows_arg]
    p = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=REPO).stdout)
    guess = p["guess"]
    bad = False

    # consistency: the numpy residual is the v-dot, omega-dot of peer_simulate's make_rhs
    sys.path.insert(0, HERE)
    try:
        from peer_simulate import make_rhs
        x = [-0.7, -0.6, 0.4, 0.28, -0.02, 0.07]
        u = (0.030, 0.005, 45 * DEG)
        th, ph = x[0], x[1]
        qa = [math.cos(ph / 2) * math.cos(th / 2), math.sin(ph / 2) * math.cos(th / 2),
              math.cos(ph / 2) * math.sin(th / 2), -math.sin(ph / 2) * math.sin(th / 2)]  # (phi, theta, psi=0)
        k = [-math.sin(th), math.sin(ph) * math.cos(th), math.cos(ph) * math.cos(th)]
        v = [x[3] * math.cos(x[4]) * math.cos(x[5]), x[3] * math.sin(x[5]), x[3] * math.sin(x[4]) * math.cos(x[5])]
        state = np.array([0, 0, 0, *qa, *v, *(x[2] * kk for kk in k)])
        ref = make_rhs(dict(p, controls=list(u)))(0.0, state)[7:13]
        d_np = np.max(np.abs(make_residual_numpy(p, u)(np.array(x)) - ref))
        d_m = np.max(np.abs(np.array(make_residual_math(p, u)(x)) - ref))
        print(f"residual cross-check against peer_simulate.make_rhs: numpy {d_np:.1e}, math {d_m:.1e}")
        bad |= max(d_np, d_m) > 1e-12
    except ImportError as e:
        print(f"(residual cross-check against peer_simulate.make_rhs skipped: {e})")

    # (1) single solves from the default guess
    print("\n(1) one steady-spiral solve from the default guess (theta=-10 deg, phi=-10 deg, w3=0.1 rad/s, V=0.3 m/s, alpha=beta=0)")
    print(f"    glidefish: spiral::solve, {p['options']['damping']} (dogleg), |f|inf <= {p['options']['residual_tolerance']:g}; "
          f"scipy: fsolve(xtol=1e-12), forward-difference Jacobian")
    for t in p["timed"]:
        u = t["controls"]; xr = t["solution"]["x"]
        label = f"({u[0]*1e3:g} g, {u[1]*1e2:g} cm, {u[2]/DEG:g} deg)"
        print(f"  {label}: glidefish {fmt_x(xr)} in {t['solution']['iterations']} iterations, "
              f"median {t['median_s']*1e6:8.2f} us over {t['repeats']} (fastest {t['min_s']*1e6:.2f} us)")
        pn = t["plain_newton"]
        if pn["converged"]:
            print(f"    plain Newton (Damping::None): {pn['solution']['iterations']} iterations, median {pn['median_s']*1e6:8.2f} us")
        else:
            print(f"    plain Newton (Damping::None) from the default guess fails: {pn['error']}")
        for name, make in RESIDUALS.items():
            f = make(p, u)
            xs, nfev, why = scipy_solve(f, guess)
            if xs is None:
                print(f"    scipy[{name}]: FAILED: {why}")
                bad = True
                continue
            diff = max(abs(xs[i] - xr[i]) for i in range(6))
            tm = median_time(lambda: fsolve(f, guess, xtol=1e-12, full_output=True), a.repeats)
            print(f"    scipy[{name:5s}]: {nfev:3d} residual evaluations, median {tm*1e6:9.1f} us over {a.repeats}; "
                  f"max |x_scipy - x_ours| = {diff:.1e}; glidefish is {tm / t['median_s']:6.0f}x faster")
            bad |= diff > 1e-8

    # (2) Table 5.2
    if table is None:
        print(f"\n(2) Table 5.2 cross-check skipped: {a.table} not found (--table PATH)")
    else:
        print("\n(2) Table 5.2: every row solved from the default guess; dev = max over the six states of "
              "|solution - table| / test tolerance (<= 1 passes)")
        print(f"   {'m0 g':>4s} {'rp cm':>5s} {'tail':>4s} | {'glidefish, default guess only':29s} | {'glidefish spiral::solve (timed)':41s} | scipy fsolve[math], default guess")
        ok_r = ok_s = 0
        notes = []
        for row, rr in zip(table, p["rows"]):
            u = (row[0] * 1e-3, row[1] * 1e-2, row[2] * DEG)
            ref = row[3:9]
            name = f"({row[0]:g} g, {row[1]:g} cm, {row[2]:g} deg)"

            def dev(x):
                got = [x[0] / DEG, x[1] / DEG, x[2], x[3], x[4] / DEG, x[5] / DEG]
                return max(abs(got[i] - ref[i]) / TABLE_TOL[i] for i in range(6))

            def cell(r, who):
                if not r["converged"]:
                    notes.append(f"{name} {who}: {r['error']}")
                    return "FAILS (see below)"
                sol = r["solution"]
                how = "" if sol["start"] == "default guess" else " (continuation; its last step)"
                t = f", {r['median_s']*1e6:6.1f} us" if "median_s" in r else ""
                return f"ok {sol['iterations']:3d} it{t}, dev {dev(sol['x']):4.2f}{how}"

            alone, full = rr["default_guess_only"], rr["solve"]
            ok_r += alone["converged"]
            fm = make_residual_math(p, u)
            xs, nfev, why = scipy_solve(fm, guess)
            if xs is not None:
                ok_s += 1
                tm = median_time(lambda: fsolve(fm, guess, xtol=1e-12, full_output=True), a.row_repeats)
                sc = f"ok {nfev:3d} evals, {tm*1e6:6.0f} us, dev {dev(xs):4.2f}"
                if full["converged"]:
                    agree = max(abs(xs[i] - full['solution']['x'][i]) for i in range(6))
                    sc += f", |x - ours| {agree:.0e}"
                    if agree > 1e-8:  # both physical spirals of the same controls: must be the same
                        notes.append(f"{name}: scipy and glidefish reach different spirals (max |dx| = {agree:.1e})")
                        bad = True
            else:
                sc = "FAILS (see below)"
                notes.append(f"{name} scipy: {why}")
            print(f"   {row[0]:4g} {row[1]:5g} {row[2]:4g} | {cell(alone, 'glidefish, default guess only'):29s} | "
                  f"{cell(full, 'glidefish spiral::solve'):41s} | {sc}")
            bad |= not full["converged"] or dev(full["solution"]["x"]) > 1.0
        for n in notes:
            print(f"   - {n}")
        print(f"   from the default guess alone: glidefish converges on {ok_r}/{len(table)} rows, scipy fsolve on {ok_s}/{len(table)}; "
              f"glidefish spiral::solve (default guess, then continuation) on "
              f"{sum(r['solve']['converged'] for r in p['rows'])}/{len(table)}")

    # (3) the sweep
    sw = p["sweep"]
    print(f"\n(3) 1,000-point sweep: m0 {sw['m0'][0]*1e3:g}-{sw['m0'][1]*1e3:g} g x tail {sw['tail'][0]/DEG:g}-{sw['tail'][1]/DEG:g} deg "
          f"({int(sw['m0'][2])} x {int(sw['tail'][2])}), r_p1 = {sw['rp1']*1e2:g} cm, sequential, serpentine order, warm starts")
    print(f"  glidefish: median {sw['median_s']*1e3:8.2f} ms total over {sw['repeats']} sweeps "
          f"({sw['median_s']*1e3:.1f} us/point; fastest sweep {sw['min_s']*1e3:.2f} ms), "
          f"{sw['iterations']} Newton iterations, {sw['fallbacks']} fall-backs")
    if a.no_sweep:
        print("  scipy: skipped (--no-sweep)")
    else:
        times = []
        for _ in range(a.sweep_repeats):
            t0 = time.perf_counter()
            xs, fb, failed, nfev = scipy_sweep(p, sw, make_residual_math)
            times.append(time.perf_counter() - t0)
        times.sort()
        tm = times[len(times) // 2]
        tmin = times[0]
        xr = sw["x"]
        diff = max(max(abs(xs[n][i] - xr[n][i]) for i in range(6)) for n in range(len(xr)) if not math.isnan(xs[n][0]))
        print(f"  scipy fsolve[math]: median {tm*1e3:8.1f} ms total over {a.sweep_repeats} sweeps (fastest {tmin*1e3:.1f} ms), {nfev} residual evaluations, "
              f"{fb} fall-backs to the default guess, {failed} points failed")
        print(f"  max |x_scipy - x_ours| over the grid = {diff:.1e}; glidefish is {tm / sw['median_s']:.0f}x faster "
              f"(median/median; fastest/fastest {tmin / sw['min_s']:.0f}x)")
        bad |= diff > 1e-8 or failed > 0

    if bad:
        sys.exit("a check failed (see above): the two solvers or the table disagree")


if __name__ == "__main__":
    main()
