#!/usr/bin/env python3
"""Plots the output of hrik_selfmotion: joint angles and feasible sets over the self-motion.

Top: the seven joint angles over the self-motion (arm angle psi), with the
closed-form feasible set of joint 3 shaded and the edges of those of joints
1 and 2 dashed. Middle: the
existence measure k of the closed form with joint 3 fixed, over its value
(k < 0: no solution), feasible intervals shaded. Bottom: the same for joints
1 and 2.

usage: plot_selfmotion.py DIR --out file.png [--title TEXT]
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = plt.get_cmap("tab10").colors
K_FLOOR = -1.0  # k has no common scale far from its zero; clip the plots here


def read_csv(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"plot_selfmotion: cannot read {path}: {e.strerror}")


def column(rows, name):
    return np.array([float(r[name]) for r in rows])


def with_breaks(x, deg):
    """x and angles in degrees with NaN inserted where the angle wraps, so that
    a line leaving at +180 does not streak across the plot back to -180."""
    at = np.nonzero(np.abs(np.diff(deg)) > 180.0)[0] + 1
    return np.insert(x, at, np.nan), np.insert(deg, at, np.nan)


def arcs(intervals, joint):
    """Feasible intervals of a joint in degrees, split where they pass +-180."""
    out = []
    for r in intervals:
        if int(r["joint"]) != joint:
            continue
        lo, hi = float(r["lower_deg"]), float(r["upper_deg"])
        if hi - lo >= 360.0 - 1e-9:
            out.append((-180.0, 180.0))
        elif hi > 180.0:
            out += [(lo, 180.0), (-180.0, hi - 360.0)]
        else:
            out.append((lo, hi))
    return out


def describe(intervals, joint):
    """The feasible intervals of a joint as text, unsplit, in degrees."""
    rows = [r for r in intervals if int(r["joint"]) == joint]
    if not rows:
        return "none"
    if len(rows) == 1 and float(rows[0]["upper_deg"]) - float(rows[0]["lower_deg"]) >= 360.0 - 1e-9:
        return "the whole circle"
    return " and ".join(f"[{float(r['lower_deg']):.2f}, {float(r['upper_deg']):.2f}] deg" for r in rows)


def plot_k(ax, sweep, intervals, joint, colour, light=False):
    x = np.degrees(column(sweep, "value_rad"))
    k = column(sweep, f"k_joint{joint}")
    status = [r[f"status_joint{joint}"] for r in sweep]
    for i, (lo, hi) in enumerate(arcs(intervals, joint)):
        ax.axvspan(lo, hi, color=colour, alpha=0.15, lw=0,
                   label="feasible set (closed form)" if i == 0 else None)
    ax.plot(x, np.maximum(k, K_FLOOR), color=colour, lw=1.2 if light else 1.8,
            alpha=0.7 if light else 1.0, label=f"k, joint {joint} fixed")
    # Statuses other than solved / infeasible (e.g. near-singular) as markers.
    odd = [i for i, s in enumerate(status) if s not in ("solved", "fixed-joint-infeasible")]
    for s in sorted({status[i] for i in odd}):
        idx = [i for i in odd if status[i] == s]
        ax.plot(x[idx], np.maximum(k[idx], K_FLOOR), "kx", ms=6, label=f"status {s}")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlim(-180, 180)
    ax.set_xticks(range(-180, 181, 45 if light else 30))
    lo = max(K_FLOOR, k.min())
    hi = max(k.max(), 0.0)
    pad = 0.08 * (hi - lo)
    ax.set_ylim(lo - pad, hi + pad)
    ax.set_xlabel(f"fixed value of joint {joint} [deg]")
    ax.set_ylabel("k  (< 0: no solution)")
    if k.min() < K_FLOOR:
        ax.text(0.02, 0.03, f"k < {K_FLOOR:g} drawn at {K_FLOOR:g}", transform=ax.transAxes, fontsize=7)
    ax.set_title(f"joint {joint} fixed: k >= 0 on {describe(intervals, joint)}", fontsize=9 if light else 10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7 if light else 8, loc="best")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dir", help="output directory of hrik_selfmotion")
    p.add_argument("--out", required=True, help="PNG file to write")
    p.add_argument("--title", default="Self-motion of one S-R-S arm")
    a = p.parse_args()

    motion = read_csv(os.path.join(a.dir, "selfmotion.csv"))
    sweep = read_csv(os.path.join(a.dir, "fixed_joint_sweep.csv"))
    intervals = read_csv(os.path.join(a.dir, "feasible_intervals.csv"))

    fig = plt.figure(figsize=(10, 12), layout="constrained")
    grid = fig.add_gridspec(3, 2, height_ratios=[1.5, 1.0, 0.8])
    top = fig.add_subplot(grid[0, :])
    mid = fig.add_subplot(grid[1, :])
    low = [fig.add_subplot(grid[2, 0]), fig.add_subplot(grid[2, 1])]

    # Top: joints over the self-motion; the feasible set of joint 3 shaded,
    # those of joints 1 and 2 as dashed edges.
    psi = np.degrees(column(motion, "psi_rad"))
    for i, (lo, hi) in enumerate(arcs(intervals, 3)):
        top.axhspan(lo, hi, color=COLOURS[2], alpha=0.15, lw=0,
                    label="q3 feasible set" if i == 0 else None)
    for joint in (1, 2):
        edges = [e for lo, hi in arcs(intervals, joint) if hi - lo < 360.0 for e in (lo, hi)]
        for i, e in enumerate(sorted(set(edges) - {-180.0, 180.0})):
            top.axhline(e, color=COLOURS[joint - 1], lw=0.9, ls="--",
                        label=f"q{joint} feasible-set edges" if i == 0 else None)
    for j in range(7):
        x, y = with_breaks(psi, np.degrees(column(motion, f"q{j + 1}_rad")))
        top.plot(x, y, color=COLOURS[j], lw=2.2 if j == 2 else 1.4, label=f"q{j + 1}")
    bad = [i for i, r in enumerate(motion) if r["status"] != "solved"]
    if bad:
        top.plot(psi[bad], np.zeros(len(bad)), "kx", label="not solved")
    top.set_xlim(-180, 180)
    top.set_ylim(-180, 180)
    top.set_xticks(range(-180, 181, 30))
    top.set_yticks(range(-180, 181, 30))
    top.set_xlabel("arm angle psi [deg]")
    top.set_ylabel("joint angle [deg]")
    top.set_title("self-motion: joint angles over the arm angle, TCP fixed", fontsize=10)
    top.grid(alpha=0.3)
    top.legend(ncol=6, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.1))

    plot_k(mid, sweep, intervals, 3, COLOURS[2])
    plot_k(low[0], sweep, intervals, 1, COLOURS[0], light=True)
    plot_k(low[1], sweep, intervals, 2, COLOURS[1], light=True)

    fig.suptitle(a.title)
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
