#!/usr/bin/env python3
"""Live terminal monitor of the daemon: status of the newest command and the
latency statistics, refreshed once per second.

    PYTHONPATH=build/lcmtypes/python .venv/bin/python tools/monitor/hrik_monitor.py [--lcm-url URL]
"""
import argparse
import sys
import time

import lcm

from hrik_lcm import joint_command_t, rt_stats_t

STATUS = {v: k[len("STATUS_"):] for k, v in vars(joint_command_t).items() if k.startswith("STATUS_")}
# The counters of the targets and paths rejected at the input (docs/lcm_messages.md).
REJECTIONS = ("invalid_number", "invalid_quaternion", "unknown_arm", "stale", "out_of_order", "malformed", "foreign")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--lcm-url", default="udpm://239.255.76.67:7667?ttl=0")
    p.add_argument("--command-channel", default="HRIK_JOINT_COMMAND")
    p.add_argument("--stats-channel", default="HRIK_RT_STATS")
    p.add_argument("--once", action="store_true", help="print one stats table and exit")
    a = p.parse_args()
    lc = lcm.LCM(a.lcm_url)
    state = {"command": None, "stats": None, "commands": 0}

    def on_command(_, data):
        state["command"] = joint_command_t.decode(data)
        state["commands"] += 1

    def on_stats(_, data):
        state["stats"] = rt_stats_t.decode(data)

    lc.subscribe(a.command_channel, on_command)
    lc.subscribe(a.stats_channel, on_stats)
    last = 0.0
    while True:
        lc.handle_timeout(100)
        s = state["stats"]
        if s is None or time.time() - last < 1.0:
            continue
        last = time.time()
        out = []
        c = state["command"]
        if c is not None:
            out.append("command: tick %d, target %d, status %s%s, %d iterations, %.1f us, TCP error %.1e m"
                       % (c.tick, c.target_seq, STATUS.get(c.status, c.status), " HOLDING" if c.holding else "",
                          c.iterations, c.solve_time_us, c.tcp_position_error))
        out.append("uptime %.1f s, %s, memory %s, %d commands seen"
                   % (s.uptime_s, "SCHED_FIFO" if s.realtime_scheduling else "normal scheduling",
                      "locked" if s.memory_locked else "not locked", state["commands"]))
        out.append("%-13s %9s %9s %9s %9s %9s %9s %7s" % ("us", "count", "p50", "p99", "p99.9", "max", "budget", "misses"))
        for h in s.histogram:
            out.append("%-13s %9d %9.1f %9.1f %9.1f %9.1f %9s %7d"
                       % (h.name, h.count, h.p50_us, h.p99_us, h.p999_us, h.max_us,
                          "%.0f" % h.budget_us if h.budget_us > 0 else "-", h.deadline_misses))
        counters = dict(zip(s.counter_name, s.counter_value))
        # Loss first, zero or not: lost packets must never be invisible.
        out.append("loss: socket drops %d (kernel, LCM receive socket), target seq gaps %d, commands dropped %d"
                   % (counters.get("socket_drops", 0), counters.get("target_seq_gaps", 0),
                      counters.get("commands_dropped", 0)))
        rejected = sum(counters.get(n, 0) for n in REJECTIONS)
        out.append("targets and paths: received %d + %d = accepted %d + %d + rejected %d + unplayable paths %d; "
                   "joint states: received %d, accepted %d, rejected %d, out of limits %d, stale %d"
                   % (counters.get("targets_received", 0), counters.get("paths_received", 0),
                      counters.get("targets_accepted", 0), counters.get("paths_accepted", 0), rejected,
                      counters.get("paths_unplayable", 0),
                      counters.get("joint_states_received", 0), counters.get("joint_states_accepted", 0),
                      counters.get("joint_states_rejected", 0), counters.get("joint_states_out_of_limits", 0),
                      counters.get("joint_states_stale", 0)))
        out.append("paths: planned %d, played %d, superseded %d, preempted %d; rows flagged %d, held %d"
                   % tuple(counters.get(n, 0) for n in ("paths_planned", "paths_played", "paths_superseded",
                                                         "paths_preempted", "path_rows_flagged", "path_rows_held")))
        nonzero = ["%s=%d" % (n, v) for n, v in zip(s.counter_name, s.counter_value) if v]
        out.append("counters: " + " ".join(nonzero))
        sys.stdout.write(("" if a.once else "\x1b[2J\x1b[H") + "\n".join(out) + "\n")
        sys.stdout.flush()
        if a.once:
            return 0


if __name__ == "__main__":
    sys.exit(main())
