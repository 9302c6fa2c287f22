#!/usr/bin/env python3
"""Side-by-side: one H-infinity synthesis with glidefish and with python-control's hinfsyn.

Two sets of plants, each at n = 12 and n = 20 states (3 disturbances, 2 controls, 3
performance outputs, 2 measurements, D11 and D22 nonzero): glidefish's seeded random plants
(tests/support/hinf_plants.rs) and python-control's `control.rss` plants (seeded through
numpy). Runs the Rust example `hinfsyn_timing` on both (it prints the plants, its gamma and
its median time per synthesis as JSON), then calls python-control's `hinfsyn` (SLICOT SB10AD through slycot, as shipped: gamma = 1e100,
job 3) on the same plants, checks that both gammas agree to 1e-2 relative and prints the
times and their ratio.

    python3 bench/hinfsyn_vs_python.py [--repeats 3] [--rust-repeats 50] [--sets glidefish,rss]

On these plants SB10AD's search from gamma = 1e100 (bisection, then scanning) is what
costs python-control its time (83 s at n = 12 in one run on a loaded 2-core machine);
python-control's own report of 0.19 s (n = 12) and 0.76 s (n = 20) is for other plants.

A third column times slycot's SB10AD called directly with a good start, gamma0 = 2 x the
optimum (what a user who already knows a bracket would do): it isolates the Fortran's own
cost from python-control's choice of start.

glidefish's time is without the closed-loop H-infinity norm (python-control's hinfsyn does
not compute it either); the time with it is printed too. Skips (exit 0) without numpy,
control or slycot.
"""
import argparse, json, os, subprocess, sys, time

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--rust-repeats", type=int, default=50)
    ap.add_argument("--sets", default="glidefish,rss",
                    help="plant sets to time: glidefish (SB10AD takes minutes on these), rss, or both")
    args = ap.parse_args()
    try:
        import numpy as np
        import control, slycot
    except ImportError as e:
        print(f"skipped: {e}; pip install numpy control slycot")
        return 0
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    # python-control's own kind of random plant: control.rss (stable, seeded through numpy),
    # 5 inputs (3 w, 2 u) and 5 outputs (3 z, 2 y), with identity blocks added to D12 and D21
    # (full rank, as in glidefish's plants)
    rss = []
    for n in (12, 20):
        np.random.seed(n)
        g = control.rss(n, 5, 5, strictly_proper=False)
        d = np.array(g.D, dtype=float)
        d[2, 3] += 1.0; d[1, 4] += 1.0; d[3, 2] += 1.0; d[4, 1] += 1.0
        rss.append({"label": f"control.rss seed {n}", "A": np.asarray(g.A).tolist(), "B": np.asarray(g.B).tolist(),
                    "C": np.asarray(g.C).tolist(), "D": d.tolist(), "nmeas": 2, "ncon": 2})
    out = subprocess.run(["cargo", "run", "--quiet", "--release", "-p", "glidefish", "--example", "hinfsyn_timing", "--",
                          str(args.rust_repeats), "--stdin"], cwd=root, check=True, capture_output=True, text=True,
                         input=json.dumps(rss)).stdout
    sets = set(args.sets.split(","))
    rows = [r for r in json.loads(out) if ("rss" in sets if r["label"].startswith("control.rss") else "glidefish" in sets)]
    print(f"python-control {control.__version__}, slycot {slycot.__version__}; medians of {args.repeats} (python) "
          f"and {args.rust_repeats} (glidefish) runs")
    print(f"{'plant':<22} {'n':>3} {'gamma glidefish':>16} {'gamma slycot':>16} {'rel':>8} {'glidefish':>11} {'(+norm)':>10} {'python-control':>15} {'ratio':>8} {'SB10AD(2g*)':>12} {'ratio':>7}")
    ok = True
    for r in rows:
        P = control.ss(*(np.array(r[k], dtype=float) for k in ("A", "B", "C", "D")))
        times, gam = [], None
        for _ in range(args.repeats):
            t = time.perf_counter()
            K, CL, gam, rcond = control.hinfsyn(P, r["nmeas"], r["ncon"])
            times.append(time.perf_counter() - t)
        tp = sorted(times)[len(times) // 2]
        warm = []
        for _ in range(max(args.repeats, 5)):
            t = time.perf_counter()
            slycot.sb10ad(P.nstates, P.ninputs, P.noutputs, r["ncon"], r["nmeas"], 2.0 * gam, P.A, P.B, P.C, P.D)
            warm.append(time.perf_counter() - t)
        tw = sorted(warm)[len(warm) // 2]
        rel = abs(r["gamma"] - gam) / gam
        ok &= rel <= 1e-2
        print(f"{r['label']:<22} {r['n']:>3} {r['gamma']:>16.8g} {gam:>16.8g} {rel:>8.1e} {r['seconds']*1e3:>9.3f}ms {r['seconds_with_norm']*1e3:>8.3f}ms "
              f"{tp*1e3:>13.1f}ms {tp / r['seconds']:>7.0f}x {tw*1e3:>10.2f}ms {tw / r['seconds']:>6.1f}x")
    if not ok:
        print("gamma disagreement above 1e-2")
        return 1
    return 0

if __name__ == "__main__":
    sys.exit(main())
