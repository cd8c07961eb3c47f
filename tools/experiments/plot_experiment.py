#!/usr/bin/env python3
"""Figures of the reachability experiment from hrik_experiment's CSV files.

    .venv/bin/python tools/experiments/plot_experiment.py --out DIR [--csv FILE ...]

Reads every DIR/*_runs.csv (or the files given) and writes, per model, into DIR:
  <model>_subchains_error_vs_eps.png  error rate vs eps, one line per n
  <model>_subchains_time_vs_n.png     median solve time vs n, one line per eps
  <model>_variants_error_vs_eps.png   error rate of the variants and KDL vs eps
  <model>_variants_time_vs_eps.png    median solve time of the variants and KDL vs eps
  <model>_iterative_vs_n.png          subchains-iterative: error and time vs n (if n was varied)
  <model>_search_vs_samples.png       one arm: the parametrisation searches vs their sample budget
"""
import argparse
import collections
import csv
import glob
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def eps_key(label):
    return float("inf") if label == "none" else float(label)


def load(paths):
    """{model: {(solver, n, eps): [runs, valid, times, motions]}} with n an int or None."""
    cells = collections.defaultdict(lambda: collections.defaultdict(lambda: [0, 0, [], []]))
    for path in paths:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                n = int(row["n"]) if row["n"] else None
                c = cells[row["model"]][(row["solver"], n, row["eps_deg"])]
                c[0] += 1
                c[1] += int(row["valid"])
                c[2].append(float(row["time_us"]))
                c[3].append(float(row["max_motion_rad"]))
    return cells


def error_rate(c):
    return 100.0 * (c[0] - c[1]) / c[0]


def median(c):
    return float(np.median(c[2]))


def eps_axis(ax, eps_labels):
    ax.set_xticks(range(len(eps_labels)))
    ax.set_xticklabels(eps_labels)
    ax.set_xlabel("feasible angles deviation eps (deg; none = random guess)")


def save(fig, out, model, name):
    path = os.path.join(out, f"{model}_{name}.png")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print("wrote", path)


def plot_model(model, cells, out):
    eps_labels = sorted({k[2] for k in cells}, key=eps_key)
    x = range(len(eps_labels))
    sub_n = sorted({k[1] for k in cells if k[0] == "subchains"})

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for n in sub_n:
        ax.plot(x, [error_rate(cells[("subchains", n, e)]) for e in eps_labels], marker="o", label=f"n = {n}")
    eps_axis(ax, eps_labels)
    ax.set_ylabel("error rate (%)")
    ax.set_title(f"{model}: closed-form subchains, errors vs initial-guess deviation")
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, out, model, "subchains_error_vs_eps")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for e in eps_labels:
        ax.plot(sub_n, [median(cells[("subchains", n, e)]) for n in sub_n], marker="o", label=f"eps {e}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("iteration budget n")
    ax.set_ylabel("median solve time (us)")
    ax.set_title(f"{model}: closed-form subchains, time vs n")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, ncol=2)
    save(fig, out, model, "subchains_time_vs_n")

    # The variants: subchains at its smallest and largest n, every other
    # solver at each of its budgets (the iterative variant as configured has
    # n empty), the nonlinear baseline, KDL.
    variants = []
    if sub_n:
        variants += [("subchains", sub_n[0]), ("subchains", sub_n[-1])] if len(sub_n) > 1 else [("subchains", sub_n[0])]
    others = {(k[0], k[1]) for k in cells if k[0] != "subchains" and not k[0].startswith("search")}
    variants += sorted(others, key=lambda v: (v[0], -1 if v[1] is None else v[1]))
    # Errors on a symmetric log scale: 0.02 % and 60 % on one figure.
    for what, fn, ylabel, log in (("error", error_rate, "error rate (%)", "symlog"),
                                  ("time", median, "median solve time (us)", "log")):
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for solver, n in variants:
            ys = [fn(cells[(solver, n, e)]) if (solver, n, e) in cells else np.nan for e in eps_labels]
            ax.plot(x, ys, marker="o", label=solver + (f" n = {n}" if n is not None else ""))
        eps_axis(ax, eps_labels)
        ax.set_ylabel(ylabel)
        if log == "symlog":
            ax.set_yscale("symlog", linthresh=0.1)
            ax.set_ylim(bottom=0)
        else:
            ax.set_yscale(log)
        ax.set_title(f"{model}: variants, {what} vs initial-guess deviation")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
        save(fig, out, model, f"variants_{what}_vs_eps")

    it_n = sorted({k[1] for k in cells if k[0] == "subchains-iterative" and k[1] is not None})
    if it_n:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
        for e in eps_labels:
            cs = [cells[("subchains-iterative", n, e)] for n in it_n]
            a1.plot(it_n, [error_rate(c) for c in cs], marker="o", label=f"eps {e}")
            a2.plot(it_n, [median(c) for c in cs], marker="o", label=f"eps {e}")
        a1.set_ylabel("error rate (%)")
        a2.set_ylabel("median solve time (us)")
        a2.set_yscale("log")
        for a in (a1, a2):
            a.set_xlabel("iteration budget n per restart")
            a.grid(alpha=0.3, which="both")
        a1.legend(fontsize=8, ncol=2)
        fig.suptitle(f"{model}: closed-form subchains iterative vs n")
        save(fig, out, model, "iterative_vs_n")

    searches = sorted({k[0] for k in cells if k[0].startswith("search")})
    if searches:
        # Not found vs budget from a random start (none) and from a near one;
        # time over every eps (eps only moves the starting value); how far
        # the first valid sample lies from the near guess.
        near = next((e for e in eps_labels if e != "none" and float(e) > 0), eps_labels[0])
        fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 4.5))
        for i, solver in enumerate(searches):
            colour = f"C{i}"
            label = solver[len("search "):]
            ns = sorted({k[1] for k in cells if k[0] == solver})
            a1.plot(ns, [error_rate(cells[(solver, n, "none")]) for n in ns], marker="o", color=colour,
                    label=f"{label}, eps none")
            a1.plot(ns, [error_rate(cells[(solver, n, near)]) for n in ns], marker="s", ls="--", color=colour,
                    label=f"{label}, eps {near}")
            a2.plot(ns, [float(np.median([t for e in eps_labels for t in cells[(solver, n, e)][2]])) for n in ns],
                    marker="o", color=colour, label=label)
            a3.plot(ns, [float(np.median(cells[(solver, n, near)][3])) for n in ns], marker="s", ls="--",
                    color=colour, label=label)
        a1.set_ylabel("not found (%)")
        a1.set_yscale("symlog", linthresh=0.1)
        a2.set_ylabel("median search time (us), all eps")
        a3.set_ylabel("median largest joint motion (rad)")
        a3.set_title(f"motion from the guess, eps {near}", fontsize=10)
        a1.set_title("no valid sample found", fontsize=10)
        a2.set_title("search time", fontsize=10)
        for a in (a1, a2, a3):
            a.set_xscale("log", base=2)
            a.set_xlabel("samples of the parameter (budget)")
            a.grid(alpha=0.3, which="both")
        a1.legend(fontsize=8)
        a2.legend(fontsize=8)
        fig.suptitle(f"{model}: one arm, first valid sample of a search over each parametrisation")
        save(fig, out, model, "search_vs_samples")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True, help="directory of the CSV files and the figures")
    p.add_argument("--csv", nargs="*", help="CSV files (default: OUT/*_runs.csv)")
    a = p.parse_args()
    paths = a.csv or sorted(glob.glob(os.path.join(a.out, "*_runs.csv")))
    if not paths:
        raise SystemExit(f"no *_runs.csv in {a.out}")
    for model, cells in load(paths).items():
        plot_model(model, cells, a.out)


if __name__ == "__main__":
    main()
