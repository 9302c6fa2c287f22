#!/usr/bin/env python3
"""A tour of the Python bindings: Table 5.2, a spiral plotted with matplotlib, a small basin map.

    pip install ./crates/glidefish-py matplotlib
    python3 examples/python/tour.py [--out DIR]

Writes DIR/spiral.png (the 3-D path and the approach to the steady spiral) and
DIR/basin.png (convergence time over initial roll and pitch), and prints Table 5.2.
"""
import argparse
import os

import numpy as np

import glidefish as gf


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=".")
    out = ap.parse_args().out
    os.makedirs(out, exist_ok=True)

    # Table 5.2: the printed steady spirals beside the computed ones
    print(f"{'m0 g':>5} {'rp1 cm':>6} {'tail':>5} {'θ table':>8} {'θ':>9} {'φ table':>8} {'φ':>9} {'V':>7} stable")
    for r in gf.table_5_2():
        print(f"{r['m0_g']:5.0f} {r['r_p1_cm']:6.1f} {r['delta_deg']:5.0f} {r['theta_deg_table']:8.2f} {r['theta_deg']:9.3f} {r['phi_deg_table']:8.2f} {r['phi_deg']:9.3f} {r['V_m_s']:7.4f} {r['stable']}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # the README's main job: the glider settles on the spiral of Table 5.2
    v = gf.Vehicle.builtin("miniature-glider")
    s = v.spiral(m0="30g", r_p1="0.5cm", tail="45deg")
    run = gf.simulate(v, m0="30g", r_p1="0.5cm", tail="45deg", duration="120s")
    fig = plt.figure(figsize=(11, 4.5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.plot(run["x_m"], run["y_m"], run["z_m"], lw=1)
    ax.invert_zaxis()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("depth (m)")
    ax.set_title(f"miniature glider, 30 g, 0.5 cm, 45°: R = {s.R_m:.3f} m")
    ax2 = fig.add_subplot(1, 2, 2)
    ax2.plot(run["t_s"], run["theta_deg"], label="θ (deg)")
    ax2.plot(run["t_s"], run["phi_deg"], label="φ (deg)")
    ax2.axhline(s.theta_deg, ls="--", c="C0", lw=0.8)
    ax2.axhline(s.phi_deg, ls="--", c="C1", lw=0.8)
    ax2.set_xlabel("t (s)")
    ax2.set_title("attitude; dashed: the steady spiral (vehicle.spiral)")
    ax2.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "spiral.png"), dpi=110)

    # a small basin map (§5.2.4): 21 × 21 initial (φ, θ), the others at the spiral's own values
    done = []
    b = gf.basin(v, vary={"phi": "-80deg..80deg:21", "theta": "-80deg..80deg:21"}, progress=lambda k, n: done.append(k))
    t = b["time_s"].reshape(21, 21)
    fig, ax = plt.subplots(figsize=(6, 5))
    im = ax.imshow(t.T, origin="lower", extent=[-80, 80, -80, 80], aspect="auto", cmap="viridis")
    ax.plot(s.phi_deg, s.theta_deg, "wx", ms=10)
    ax.set_xlabel("initial φ (deg)")
    ax.set_ylabel("initial θ (deg)")
    ax.set_title("basin: convergence time (s); blank: not converged")
    fig.colorbar(im, ax=ax)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "basin.png"), dpi=110)
    print(f"basin: {int(b['converged'].sum())} of {len(b['index'])} starts converged; progress reported {len(done)} times")
    print(f"wrote {os.path.join(out, 'spiral.png')} and {os.path.join(out, 'basin.png')}")


if __name__ == "__main__":
    main()
