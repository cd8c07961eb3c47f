#!/usr/bin/env python3
"""Turns an LCM log of the daemon (lcm-logger) into PNG plots: the latency
histograms of the last statistics message, and the commanded joint
trajectories with their velocities.

    lcm-logger --lcm-url='udpm://239.255.76.67:7667?ttl=0' run.lcmlog   # while hrikd runs
    PYTHONPATH=build/lcmtypes/python .venv/bin/python tools/plot/plot_lcm_log.py run.lcmlog --out plots/
"""
import argparse
import os
import sys

import lcm
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from hrik_lcm import joint_command_t, rt_stats_t  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("log")
    p.add_argument("--out", default=".")
    p.add_argument("--command-channel", default="HRIK_JOINT_COMMAND")
    p.add_argument("--stats-channel", default="HRIK_RT_STATS")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    t, q, v, names, stats = [], [], [], None, None
    for event in lcm.EventLog(a.log, "r"):
        if event.channel == a.command_channel:
            c = joint_command_t.decode(event.data)
            names = c.joint_name
            t.append(c.utime * 1e-6)
            q.append(c.joint_position)
            v.append(c.joint_velocity)
        elif event.channel == a.stats_channel:
            stats = rt_stats_t.decode(event.data)
    written = []
    if stats is not None:
        hs = [h for h in stats.histogram if h.count > 0]
        fig, axes = plt.subplots(len(hs), 1, figsize=(8, 2.2 * len(hs)), squeeze=False)
        for ax, h in zip(axes[:, 0], hs):
            ax.bar(range(h.num_buckets), h.bucket_count, color="tab:blue")
            ticks = list(range(0, h.num_buckets, max(1, h.num_buckets // 8)))
            ax.set_xticks(ticks)
            ax.set_xticklabels(["%.0f" % h.bucket_upper_us[i] for i in ticks])
            ax.set_yscale("log")
            ax.set_title("%s: p50 %.1f, p99 %.1f, p99.9 %.1f, max %.1f us (%d samples, %d misses)"
                         % (h.name, h.p50_us, h.p99_us, h.p999_us, h.max_us, h.count, h.deadline_misses), fontsize=9)
            ax.set_xlabel("bucket upper edge, us (non-empty buckets)", fontsize=8)
        fig.tight_layout()
        path = os.path.join(a.out, "latency_histograms.png")
        fig.savefig(path, dpi=90)
        written.append(path)
    if t:
        t0 = t[0]
        ts = [x - t0 for x in t]
        fig, (ax_q, ax_v) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
        for j, name in enumerate(names):
            ax_q.plot(ts, [row[j] for row in q], label=name, lw=0.8)
            ax_v.plot(ts, [row[j] for row in v], lw=0.8)
        ax_q.set_ylabel("position, rad")
        ax_v.set_ylabel("velocity, rad/s")
        ax_v.set_xlabel("time, s")
        ax_q.legend(fontsize=6, ncol=3)
        fig.tight_layout()
        path = os.path.join(a.out, "joint_trajectories.png")
        fig.savefig(path, dpi=90)
        written.append(path)
    if not written:
        print("plot_lcm_log: no %s or %s messages in %s" % (a.command_channel, a.stats_channel, a.log), file=sys.stderr)
        return 1
    for w in written:
        print(w)
    return 0


if __name__ == "__main__":
    sys.exit(main())
