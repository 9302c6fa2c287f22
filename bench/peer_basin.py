#!/usr/bin/env python3
"""Side-by-side: the same basin-of-attraction trajectories with glidefish, scipy and jax/diffrax.

Runs the Rust example `basin_timing` (one thread), which draws N initial states (seeded,
uniformly in the (phi, theta, v1) box of Fig 5.2: phi, theta in [-80, 80] deg, v1 in
[0.05, 0.5] m/s, the other states those of the steady spiral), simulates each with the basin
convergence rule, and prints the model's parameters, the rule, the initial states, every
outcome and its timing as JSON. Then this script runs

* scipy: `scipy.integrate.RK45` (the stepper behind `solve_ivp(method="RK45")`) stepped by hand
  so that the *same* rule applies with the same early termination: the state
  (phi, theta, v, omega) is checked every check interval on the dense output; converged once
  it has stayed within the band (0.5 deg, 0.005 m/s, 0.01 rad/s) for the dwell time (5 s);
  stop at the time limit (200 s). Same model (eqs 3.2-3.14, quaternion attitude), same
  rtol/atol, same Dormand-Prince 5(4) pair.
* jax/diffrax (if installed): `jax.vmap` over all N initial states of `diffrax.diffeqsolve`
  (Dopri5, PIDController with the same rtol/atol), saving at the check times; the same rule
  is applied afterwards. A vmapped solve cannot stop one member early, so every member runs
  to the time limit; the jit compile is timed separately and excluded.

It checks that the converged/not-converged verdicts agree and prints the convergence-time
differences and the time per trajectory of each.

    python3 bench/peer_basin.py [--n 200] [--seed 1] [--scipy-n 200] [--no-jax]

Needs numpy and scipy (pip install numpy scipy); jax and diffrax optional
(pip install "jax[cpu]" diffrax). Run on a quiet machine: the figures are wall-clock.
"""
import argparse
import json
import os
import subprocess
import sys
import time

try:
    import numpy as np
    from scipy.integrate import RK45
except ImportError as e:  # pragma: no cover
    sys.exit(f"skipped: {e}; pip install numpy scipy")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peer_simulate import make_rhs  # noqa: E402  (the same model, written once for numpy and jax)


def reduced(x):
    """(phi, theta, v1, v2, v3, w1, w2, w3) of a 13-state vector, as glidefish's basin::reduced."""
    qw, qx, qy, qz = x[3:7]
    n = qw * qw + qx * qx + qy * qy + qz * qz
    s = 2.0 / n
    r31 = s * (qx * qz - qw * qy)
    r32 = s * (qy * qz + qw * qx)
    r33 = 1 - s * (qx * qx + qy * qy)
    theta = -np.arcsin(np.clip(r31, -1.0, 1.0))
    phi = np.arctan2(r32, r33)
    return np.concatenate([[phi, theta], x[7:13]])


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def in_band(r, target, band):
    ang, spd, rate = band
    return (abs(wrap(r[0] - target[0])) <= ang and abs(r[1] - target[1]) <= ang
            and np.all(np.abs(r[2:5] - target[2:5]) <= spd) and np.all(np.abs(r[5:8] - target[5:8]) <= rate))


def state_from_euler(s9):
    """13-state vector at the origin from (phi, theta, psi, v1, v2, v3, w1, w2, w3)."""
    phi, theta, psi = s9[0], s9[1], s9[2]
    cr, sr = np.cos(phi / 2), np.sin(phi / 2)
    cp, sp = np.cos(theta / 2), np.sin(theta / 2)
    cy, sy = np.cos(psi / 2), np.sin(psi / 2)
    q = [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
         cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy]
    return np.concatenate([[0.0, 0.0, 0.0], q, s9[3:6], s9[6:9]])


def scipy_run(rhs, x0, p):
    """One basin trajectory, the glidefish rule, scipy's RK45 stepper. Returns (converged, time)."""
    dt, tmax, dwell = p["check_interval_s"], p["max_time_s"], p["dwell_s"]
    target, band = np.array(p["target"]), p["band"]
    sol = RK45(rhs, 0.0, x0, tmax, rtol=p["rtol"], atol=p["atol"])
    k, entered = 0, None
    while True:
        dense = None
        while k * dt <= sol.t:
            tc = k * dt
            if tc >= sol.t:
                y = sol.y
            else:
                dense = dense or sol.dense_output()
                y = dense(tc)
            if in_band(reduced(y), target, band):
                if entered is None:
                    entered = tc
                if tc - entered >= dwell:
                    return True, entered
            else:
                entered = None
            if tc >= tmax:
                return False, None
            k += 1
        if sol.status != "running":
            return False, None
        sol.step()


def jax_ensemble(p, x0s):
    """All members at once with jax.vmap over diffrax; returns (verdicts, times, compile_s, run_s)."""
    import jax
    jax.config.update("jax_enable_x64", True)
    import jax.numpy as jnp
    import diffrax

    rhs = make_rhs(p, jnp)
    dt, tmax = p["check_interval_s"], p["max_time_s"]
    ts = jnp.arange(0.0, tmax + dt / 2, dt)
    term = diffrax.ODETerm(lambda t, y, args: rhs(t, y))
    ctrl = diffrax.PIDController(rtol=p["rtol"], atol=p["atol"])

    def one(y0):
        s = diffrax.diffeqsolve(term, diffrax.Dopri5(), 0.0, tmax, None, y0, stepsize_controller=ctrl,
                                saveat=diffrax.SaveAt(ts=ts), max_steps=200_000)
        return s.ys

    f = jax.jit(jax.vmap(one))
    y = jnp.asarray(np.array(x0s))
    t0 = time.perf_counter()
    f(y).block_until_ready()
    compile_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    ys = np.asarray(f(y).block_until_ready())
    run_s = time.perf_counter() - t0
    target, band, dwell = np.array(p["target"]), p["band"], p["dwell_s"]
    verdicts, times = [], []
    for traj in ys:
        entered, done = None, None
        for kk, yk in enumerate(traj):
            tc = kk * dt
            if np.all(np.isfinite(yk)) and in_band(reduced(yk), target, band):
                entered = tc if entered is None else entered
                if tc - entered >= dwell:
                    done = entered
                    break
            else:
                entered = None
        verdicts.append(done is not None)
        times.append(done)
    return verdicts, times, compile_s, run_s


def compare(name, ref, verdicts, times, check_interval):
    """Print how far the peer agrees with glidefish; True when it agrees.

    The two integrators take different steps, so a start whose state grazes the band's edge
    can come out differently; we ask for 97 % equal verdicts, and for 95 % of the shared
    convergence times to agree to one check interval."""
    agree = sum(r["converged"] == v for r, v in zip(ref, verdicts))
    dts = np.array([abs(r["time_s"] - t) for r, v, t in zip(ref, verdicts, times) if r["converged"] and v])
    line = f"{name}: verdicts agree on {agree}/{len(verdicts)}"
    within = 1.0
    if dts.size:
        within = float(np.mean(dts <= check_interval * (1 + 1e-9)))
        line += (f"; |convergence-time difference| median {np.median(dts):.2f} s, "
                 f"{within * 100:.0f}% within one check interval, max {dts.max():.1f} s")
    print(line)
    return agree >= 0.97 * len(verdicts) and within >= 0.95


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=200, help="trajectories (default 200)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rust-repeats", type=int, default=5, help="glidefish repeats (the fastest counts)")
    ap.add_argument("--scipy-n", type=int, default=None, help="run scipy on only the first N (default all)")
    ap.add_argument("--no-jax", action="store_true", help="skip jax/diffrax even if installed")
    a = ap.parse_args()
    cmd = ["cargo", "run", "--release", "-q", "-p", "glidefish", "--example", "basin_timing", "--",
           str(a.n), str(a.seed), str(a.rust_repeats)]
    p = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    runs = p["runs"]
    ours = p["per_trajectory_s"]
    conv = sum(r["converged"] for r in runs)
    print(f"basin bench: miniature-glider, m0=30 g, r_p1=0.5 cm, tail=45 deg; {a.n} starts (seed {a.seed}) "
          f"in phi,theta in [-80,80] deg, v1 in [0.05,0.5] m/s; band 0.5 deg/0.005 m/s/0.01 rad/s, dwell "
          f"{p['dwell_s']:g} s, limit {p['max_time_s']:g} s, checks every {p['check_interval_s']:g} s, "
          f"rtol {p['rtol']:g}, atol {p['atol']:g}")
    print(f"glidefish (Rust DOPRI5, 1 thread): {ours * 1e3:8.3f} ms per trajectory (best of {p['repeats']}); "
          f"{conv}/{a.n} converged; {p['steps'] / a.n:.0f} steps and {p['evaluations'] / a.n:.0f} field "
          f"evaluations per trajectory")

    rhs = make_rhs(p)
    ns = a.n if a.scipy_n is None else min(a.scipy_n, a.n)
    x0s = [state_from_euler(np.array(r["x0"])) for r in runs]
    t0 = time.perf_counter()
    res = [scipy_run(rhs, x0s[i], p) for i in range(ns)]
    per = (time.perf_counter() - t0) / ns
    print(f"scipy RK45 (same rule, early stop):  {per * 1e3:8.3f} ms per trajectory over {ns}; "
          f"{sum(c for c, _ in res)}/{ns} converged")
    ok = compare("  scipy vs glidefish", runs[:ns], [c for c, _ in res], [t for _, t in res], p["check_interval_s"])
    print(f"  speed-up over scipy: {per / ours:.0f}x per trajectory")
    failed = not ok

    if not a.no_jax:
        try:
            import jax  # noqa: F401
            import diffrax  # noqa: F401
        except ImportError as e:
            print(f"jax/diffrax: skipped ({e}); pip install 'jax[cpu]' diffrax")
        else:
            v, t, comp, run = jax_ensemble(p, x0s)
            print(f"jax.vmap + diffrax Dopri5 (CPU, all {a.n} to {p['max_time_s']:g} s): {run / a.n * 1e3:8.3f} ms per "
                  f"trajectory ({run:.2f} s for the ensemble; jit compile {comp:.1f} s excluded); {sum(v)}/{a.n} converged")
            ok = compare("  diffrax vs glidefish", runs, v, t, p["check_interval_s"])
            print(f"  speed-up over diffrax: {run / a.n / ours:.0f}x per trajectory")
            failed = failed or not ok
    if failed:
        sys.exit("the peers disagree with glidefish (verdicts on more than 3% of the starts, or convergence "
                 "times on more than 5%): the models or rules differ")


if __name__ == "__main__":
    main()
