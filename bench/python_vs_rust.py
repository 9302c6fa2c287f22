#!/usr/bin/env python3
"""Side by side: the Python bindings (crates/glidefish-py) against the same work in Rust.

    python3 bench/python_vs_rust.py [--repeats 3000] [--sweep-repeats 5] [--sim-repeats 5]
                                    [--basin-points 100000] [--no-dask | --only-dask] [--cli PATH]

Runs the Rust example `python_peer_timing` (in-process timings of `spiral::solve` + stability
+ record, `spiral_grid` over 10^4 points, and the README's main simulation with its rows and
summary), then times the same calls from Python in this process:

1. `Vehicle.spiral(m0=, r_p1=, tail=)` (SI numbers, and unit strings), median of single calls;
   the goal: within 5 µs of the Rust solve;
2. `sweep_spiral(..., grid=True)` over the same 100 × 100 grid; goal ≤ 1.2× the Rust sweep;
3. `simulate(...)` of the main job (summary included, as the CLI prints it); goal ≤ 1.2× the
   CLI's time without process start (the Rust example's time; the CLI's wall time and its
   process start, `glidefish vehicle list`, are printed too);
4. a basin map of `--basin-points` points (phi × theta × v1) by `glidefish basin` and by
   `glidefish.dask.basin` on a LocalCluster of 2 worker processes: the rows must be equal
   (every column, bit for bit, NaN where the CLI's cell is empty); both wall-clock times.

Needs the wheel installed (pip install ./crates/glidefish-py), cargo, and for part 4
dask[distributed] and the CLI binary (cargo build --release -p glidefish-cli). Prints JSON
lines and a summary.
"""
import argparse
import csv
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]

try:
    import numpy as np

    import glidefish as gf
except ImportError as e:  # pragma: no cover
    print(f"skipped: {e}; pip install ./crates/glidefish-py")
    sys.exit(0)


def times(n, f):
    t = []
    for _ in range(max(1, n)):
        t0 = time.perf_counter()
        f()
        t.append(time.perf_counter() - t0)
    return statistics.median(t), min(t)


def median_time(n, f):
    return times(n, f)[0]


def rust_timings(args):
    cmd = ["cargo", "run", "--quiet", "--release", "-p", "glidefish", "--example", "python_peer_timing", "--", str(args.repeats), str(args.sweep_repeats), str(args.sim_repeats)]
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def cli_path(arg):
    for c in [arg, os.environ.get("GLIDEFISH_BIN"), os.path.join(os.environ.get("CARGO_TARGET_DIR", str(ROOT / "target")), "release", "glidefish")]:
        if c and os.path.isfile(c):
            return c
    return None


def read_csv(path):
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        rows = list(r)
    return head, rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3000)
    ap.add_argument("--sweep-repeats", type=int, default=5)
    ap.add_argument("--sim-repeats", type=int, default=5)
    ap.add_argument("--basin-points", type=int, default=100_000, choices=[1000, 10_000, 100_000])
    ap.add_argument("--no-dask", action="store_true")
    ap.add_argument("--cli")
    ap.add_argument("--only-dask", action="store_true", help="part 4 alone")
    args = ap.parse_args()
    if args.only_dask:
        return dask_part(args, cli_path(args.cli))

    rust = rust_timings(args)
    print(json.dumps({"rust": rust}))
    v = gf.Vehicle.builtin("miniature-glider")
    tail = 45 * np.pi / 180
    v.spiral(m0=0.03, r_p1=0.005, tail=tail)
    py_spiral, py_spiral_min = times(args.repeats, lambda: v.spiral(m0=0.03, r_p1=0.005, tail=tail))
    py_spiral_units = median_time(args.repeats, lambda: v.spiral(m0="30g", r_p1="0.5cm", tail="45deg"))
    m0 = 0.010 + 0.030 * np.arange(100) / 99.0
    tails = np.deg2rad(20.0 + 40.0 * np.arange(100) / 99.0)
    sw = {}

    def sweep():
        sw["d"] = gf.sweep_spiral(v, m0, 0.005, tails, grid=True)

    py_sweep, py_sweep_min = times(args.sweep_repeats, sweep)
    conv = int(sw["d"]["converged"].sum())
    py_sim, py_sim_min = times(args.sim_repeats, lambda: gf.simulate(v, m0="30g", r_p1="0.5cm", tail="45deg", duration="120s", summary=True))
    res = {
        "spiral_rust_us": rust["spiral_s"] * 1e6,
        "spiral_python_us": py_spiral * 1e6,
        "spiral_python_units_us": py_spiral_units * 1e6,
        "spiral_overhead_us": (py_spiral - rust["spiral_s"]) * 1e6,
        "sweep_rust_s": rust["sweep_s"],
        "sweep_python_s": py_sweep,
        "sweep_ratio": py_sweep / rust["sweep_s"],
        "sweep_converged_rust_python": [rust["sweep_converged"], conv],
        "simulate_rust_s": rust["simulate_s"],
        "simulate_python_s": py_sim,
        "simulate_ratio": py_sim / rust["simulate_s"],
        "min_spiral_overhead_us": (py_spiral_min - rust["spiral_min_s"]) * 1e6,
        "min_sweep_ratio": py_sweep_min / rust["sweep_min_s"],
        "min_simulate_ratio": py_sim_min / rust["simulate_min_s"],
    }
    cli = cli_path(args.cli)
    if cli:
        with tempfile.TemporaryDirectory() as d:
            start = median_time(5, lambda: subprocess.run([cli, "vehicle", "list"], capture_output=True, check=True))
            wall = median_time(args.sim_repeats, lambda: subprocess.run([cli, "simulate", "--vehicle", "miniature-glider", "--m0", "30g", "--rp1", "0.5cm", "--tail", "45deg", "--duration", "120s", "--out", os.path.join(d, "run.csv"), "--quiet"], check=True))
        res.update({"cli_process_start_s": start, "cli_simulate_wall_s": wall, "cli_simulate_minus_start_s": wall - start, "simulate_ratio_vs_cli_minus_start": py_sim / (wall - start)})
    print(json.dumps({"python": res}))

    if not args.no_dask:
        dask_part(args, cli)


def dask_part(args, cli):
    if not cli:
        print("dask part skipped: no CLI binary (cargo build --release -p glidefish-cli)")
        return
    try:
        from distributed import Client, LocalCluster

        import glidefish.dask as gd
    except ImportError as e:
        print(f"dask part skipped: {e}")
        return
    n_phi, n_theta, n_v = {1000: (10, 10, 10), 10_000: (25, 40, 10), 100_000: (100, 100, 10)}[args.basin_points]
    vary = {"phi": f"-80deg..80deg:{n_phi}", "theta": f"-80deg..80deg:{n_theta}", "v1": f"0.05m/s..0.5m/s:{n_v}"}
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "basin.csv")
        t0 = time.perf_counter()
        subprocess.run([cli, "basin", *sum((["--vary", f"{k}={r}"] for k, r in vary.items()), []), "--out", out, "--quiet"], check=True)
        cli_s = time.perf_counter() - t0
        head, rows = read_csv(out)
    os.environ["RAYON_NUM_THREADS"] = "1"  # one thread per worker process: 2 processes on 2 cores
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    t0 = time.perf_counter()
    dd = gd.basin(vary=vary, client=client)
    dask_s = time.perf_counter() - t0
    client.close()
    cluster.close()
    equal = list(dd) == head and len(rows) == len(dd["index"])
    bad_cols = []
    if equal:
        for j, k in enumerate(head):
            ref = np.array([float(r[j]) if r[j] != "" else np.nan for r in rows])
            if not np.array_equal(ref, dd[k].astype(float), equal_nan=True):
                bad_cols.append(k)
    print(json.dumps({"dask_basin": {"points": len(rows), "cli_wall_s": cli_s, "dask_wall_s": dask_s, "columns_equal": equal and not bad_cols, "differing_columns": bad_cols, "converged": int(dd["converged"].sum())}}))


if __name__ == "__main__":
    main()
