#!/usr/bin/env python3
"""The report's formation-containment run (Sim 3, Figs 7-8) from Python, drawn with matplotlib.

A virtual target T moves on a sinusoid; leaders L1-L4 hold a square around it; followers F1 and
F2 stay inside the leaders' moving hull. Left: the paths in the plane with the leaders' hull at a
few moments. Right: the formation and containment errors over time.

    PYTHONPATH=build/python /usr/bin/python3 examples/formation_containment.py --out fc.png

Exits 1 when the followers do not end inside the hull (checked here from the trajectory, and
against the library's own summary).
"""

import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import cohort  # noqa: E402

SNAPSHOTS = [0.0, 5.0, 12.5, 20.0, 30.0]  # s, where the leaders' hull is drawn


def convex_hull(points):
    """The hull of 2-D points, counter-clockwise (monotone chain)."""
    pts = sorted(map(tuple, points))

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and np.cross(np.subtract(out[-1], out[-2]), np.subtract(p, out[-2])) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(reversed(pts))
    return np.array(lower[:-1] + upper[:-1])


def inside(point, hull):
    """True when `point` is inside the counter-clockwise polygon `hull` (or on its edge)."""
    edges = np.roll(hull, -1, axis=0) - hull
    return bool(np.all(np.cross(edges, point - hull) >= -1e-9))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="formation_containment.png", help="PNG to write")
    parser.add_argument("--seed", type=int, default=None, help="seed of the random starts")
    args = parser.parse_args()

    overrides = {} if args.seed is None else {"seed": args.seed}
    scenario = cohort.Scenario.load("formation_containment_sine", overrides)
    sim = cohort.Simulation(scenario)
    summary = sim.run()
    traj = sim.trajectory()
    metrics = sim.metrics()

    roles = np.array(traj["roles"])
    ids = traj["ids"]
    xy = traj["positions"][:, :, :2]
    leaders = np.flatnonzero(roles == "leader")
    followers = np.flatnonzero(roles == "follower")
    target = np.flatnonzero(roles == "target")

    fig, (ax, ax_err) = plt.subplots(1, 2, figsize=(13, 5), gridspec_kw={"width_ratios": [1.6, 1]})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k in target:
        ax.plot(xy[:, k, 0], xy[:, k, 1], "k--", lw=1, label=f"{ids[k]} (virtual target)")
    for n, k in enumerate(leaders):
        ax.plot(xy[:, k, 0], xy[:, k, 1], color=colours[n % len(colours)], lw=1.2, label=ids[k])
    for n, k in enumerate(followers):
        ax.plot(xy[:, k, 0], xy[:, k, 1], color=colours[(len(leaders) + n) % len(colours)], lw=1.2,
                ls=":", label=ids[k])
    for t in SNAPSHOTS:
        frame = int(np.argmin(np.abs(traj["t"] - t)))
        hull = convex_hull(xy[frame, leaders])
        ax.fill(hull[:, 0], hull[:, 1], color="tab:blue", alpha=0.08)
        ax.plot(*np.vstack([hull, hull[:1]]).T, color="tab:blue", lw=0.6)
        ax.plot(xy[frame, leaders, 0], xy[frame, leaders, 1], "o", color="tab:blue", ms=4)
        ax.plot(xy[frame, followers, 0], xy[frame, followers, 1], "s", color="tab:red", ms=4)
        ax.annotate(f"t={t:g} s", xy[frame, target[0]] if len(target) else hull[0], fontsize=7,
                    xytext=(0, -14), textcoords="offset points", ha="center")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    ax.set_title("Formation-containment: paths and the leaders' hull (report Fig 7)")
    ax.legend(fontsize=7, ncol=2, loc="upper left")

    ax_err.semilogy(metrics["t"], np.maximum(metrics["formation_error"], 1e-6), label="formation error (2)")
    ax_err.semilogy(metrics["t"], np.maximum(metrics["containment_error"], 1e-6),
                    label="containment error (hull distance; 0 drawn at 1e-6)")
    ax_err.semilogy(metrics["t"], np.maximum(metrics["zeta_norm"], 1e-6), lw=0.8,
                    label="|zeta| (13)/(16)")
    ax_err.set_xlabel("t (s)")
    ax_err.set_ylabel("m")
    ax_err.set_title("Errors over time (report Fig 8)")
    ax_err.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)

    # The outcome, from the trajectory and from the library's summary.
    final_hull = convex_hull(xy[-1, leaders])
    contained = [inside(xy[-1, k], final_hull) for k in followers]
    print(f"{summary['scenario']}: formation error {summary['formation']['final_error']:.3g} m, "
          f"settled at {summary['formation']['settling_time']} s; followers inside the hull "
          f"{sum(contained)}/{len(followers)} (summary: {summary['containment']['followers_inside']})")
    print(f"wrote {args.out}")
    ok = all(contained) and summary["containment"]["followers_inside"] == len(followers)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
