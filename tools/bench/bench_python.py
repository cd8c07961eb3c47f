"""The Python module's cost over the C++ call, and the batch solve's scaling.

Single solves: each Python call to Solver.solve is timed from Python
(perf_counter_ns around the call) and compared with the time the C++
Solver::solve call took inside it (its solve_time_us, the facade's own
steady_clock); the overhead is the difference, per call. Tracking steps
along the tray demo's motion on Justin and on iiwa14 (warm start from the
last solution). Batch: solve_batch over N Justin targets from nearby guesses
at 1 and 2 threads (and more if asked), the median of R runs each.

Usage: PYTHONPATH=build/tools/python /usr/bin/python3 tools/bench/bench_python.py
       [--models DIR] [--calls N] [--batch N] [--repeats R] [--threads 1,2]
"""
import argparse
import os
import time

import numpy as np

import hrik


def stats(x):
    x = np.sort(np.asarray(x))
    q = lambda p: x[min(len(x) - 1, int(np.ceil(p * len(x))) - 1)]
    return f"{np.median(x):8.2f} {q(0.99):8.2f} {q(0.999):8.2f} {x[-1]:9.2f}"


def bench_single(name, model, config, calls, rng):
    """Tracking: every hand moves along its own circle (5 cm radius, 0.2 mm a step) from a posture
    the solver itself found, each solve warm-started from the last solution."""
    solver = hrik.Solver(model, config)
    lo, hi = model.joint_limits[:, 0], model.joint_limits[:, 1]
    start_q = 0.5 * (lo + hi) + 0.3 * (hi - lo) / 2 * rng.uniform(-1, 1, model.num_joints)
    q = solver.solve(model.forward_kinematics(start_q), start_q)["q"]
    home = model.forward_kinematics(q)
    wall, inner, statuses = [], [], {}
    for i in range(calls + 200):
        angle = i * 0.0002 / 0.05
        t = home.copy()
        t[:, 0, 3] += 0.05 * (np.cos(angle) - 1)
        t[:, 1, 3] += 0.05 * np.sin(angle)
        begin = time.perf_counter_ns()
        r = solver.solve(t, q, q_previous=q)
        end = time.perf_counter_ns()
        if r["status"] in ("solved", "reconfiguration"):  # the robot follows the command
            q = r["q"]
        if i >= 200:  # warm-up: caches, branch predictors, the first allocations
            wall.append((end - begin) * 1e-3)
            inner.append(r["solve_time_us"])
            statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    wall, inner = np.array(wall), np.array(inner)
    print(f"{name}, {len(wall)} tracking solves {statuses}, microseconds: median    p99   p99.9       max")
    print(f"  Python call (wall)          {stats(wall)}")
    print(f"  C++ Solver::solve inside    {stats(inner)}")
    print(f"  overhead (difference)       {stats(wall - inner)}")


def bench_batch(model, config, count, repeats, thread_counts, rng):
    lo, hi = model.joint_limits[:, 0], model.joint_limits[:, 1]
    qs = rng.uniform(lo * 0.8, hi * 0.8, (count, model.num_joints))
    targets = np.array([model.forward_kinematics(q) for q in qs])
    q_init = np.clip(qs + rng.normal(0, 0.05, qs.shape), lo, hi)
    times, cores = {}, {}
    reference = None
    for threads in thread_counts:
        runs, cpu = [], []
        for _ in range(repeats):
            start, start_cpu = time.perf_counter(), time.process_time()
            status, q, err = hrik.solve_batch(model, targets, q_init, config=config, threads=threads)
            runs.append(time.perf_counter() - start)
            cpu.append(time.process_time() - start_cpu)
        if reference is None:
            reference = (status, q)
        assert np.array_equal(status, reference[0]) and np.array_equal(q, reference[1]), "results differ by thread count"
        times[threads] = runs
        cores[threads] = np.median(np.array(cpu) / np.array(runs))
    print(f"solve_batch, Justin, {count} targets from guesses within 0.05 rad, {repeats} runs each:")
    # CPU seconds over wall seconds: how many cores the run actually had (other load shares them).
    print("  threads   median s    min s   solves/s   speed-up (median)   cores used (CPU s / wall s)")
    base = np.median(times[thread_counts[0]])
    for threads in thread_counts:
        m = np.median(times[threads])
        print(f"  {threads:7d} {m:10.3f} {min(times[threads]):8.3f} {count / m:10.0f} {base / m:10.2f}x"
              f" {cores[threads]:20.2f}")
    solved = np.mean(reference[0] == hrik.STATUSES.index("solved"))
    print(f"  solved: {100 * solved:.2f} %, the same results at every thread count")
    print(f"  load average while measuring (1, 5, 15 min): {os.getloadavg()} on {os.cpu_count()} CPUs")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--models", default=os.path.join(os.path.dirname(__file__), "..", "..", "models"))
    p.add_argument("--calls", type=int, default=20000)
    p.add_argument("--batch", type=int, default=20000)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--threads", default="1,2")
    a = p.parse_args()
    rng = np.random.default_rng(11)
    config = os.path.join(a.models, "solver.yaml")
    justin = hrik.Model(os.path.join(a.models, "justin.yaml"))
    iiwa = hrik.Model(os.path.join(a.models, "iiwa14.yaml"))
    bench_single("iiwa14", iiwa, config, a.calls, rng)
    bench_single("justin", justin, config, a.calls, rng)
    bench_batch(justin, config, a.batch, a.repeats, [int(t) for t in a.threads.split(",")], rng)


if __name__ == "__main__":
    main()
