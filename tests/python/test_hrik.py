"""The Python module against the shipped models: loading and its errors,
forward kinematics, single and tracking solves, the batch solve and its
independence of the thread count."""
import os

import numpy as np
import pytest

import hrik

MODELS = os.environ["HRIK_MODEL_DIR"]


@pytest.fixture(scope="module")
def justin():
    return hrik.Model(os.path.join(MODELS, "justin.yaml"))


def test_model_loads_with_names(justin):
    assert justin.name == "justin"
    assert justin.num_joints == 18
    assert justin.joint_names[0] == "torso_1"
    assert sorted(justin.arm_names) == ["left", "right"]


def test_load_errors_carry_the_loaders_message(tmp_path):
    with pytest.raises(hrik.LoadError, match="nonexistent.yaml"):
        hrik.Model(str(tmp_path / "nonexistent.yaml"))
    bad = tmp_path / "solver.yaml"
    bad.write_text("variant: no-such-variant\n")
    model = hrik.Model(os.path.join(MODELS, "iiwa14.yaml"))
    with pytest.raises(hrik.LoadError, match="variant"):
        hrik.Solver(model, str(bad))


def test_forward_kinematics_shapes_and_rotation(justin):
    poses = justin.forward_kinematics(np.zeros(justin.num_joints))
    assert poses.shape == (2, 4, 4)
    for h in poses:
        assert np.allclose(h[:3, :3] @ h[:3, :3].T, np.eye(3), atol=1e-12)
        assert np.array_equal(h[3], [0, 0, 0, 1])
    with pytest.raises(ValueError):
        justin.forward_kinematics(np.zeros(3))


def valid_configurations(model, count, seed):
    """Configurations around the middle of the static limits that the solver confirms valid
    (solved from themselves, variable limits included), with their TCP poses."""
    solver = hrik.Solver(model)
    rng = np.random.default_rng(seed)
    limits = np.nan_to_num(model.joint_limits, posinf=np.pi, neginf=-np.pi)
    mid, half = limits.mean(axis=1), 0.5 * (limits[:, 1] - limits[:, 0])
    configurations, poses = [], []
    while len(configurations) < count:
        q = mid + rng.uniform(-0.3, 0.3, model.num_joints) * half
        r = solver.solve(model.forward_kinematics(q), q)
        if r["status"] == "solved":
            configurations.append(r["q"])
            poses.append(model.forward_kinematics(r["q"]))
    return np.array(configurations), np.array(poses)


def nearby(configurations, eps, seed):
    return configurations + np.random.default_rng(seed).uniform(-eps, eps, configurations.shape)


def test_single_solve_reaches_the_targets(justin):
    configurations, targets = valid_configurations(justin, 20, seed=1)
    guesses = nearby(configurations, 0.02, seed=2)
    solver = hrik.Solver(justin)
    solved = 0
    for t, g in zip(targets, guesses):
        r = solver.solve(t, g)
        if r["status"] == "solved":
            solved += 1
            assert r["position_error"] < 1e-6
            assert np.allclose(justin.forward_kinematics(r["q"]), t, atol=1e-6)
    assert solved >= 18


def test_tracking_keeps_steps_bounded_or_flags_them(justin):
    """The tracking contract (hrik/solve/result.h): every joint within its step bound of the
    previous command, or the status says reconfiguration; the TCPs are reached either way."""
    configurations, poses = valid_configurations(justin, 1, seed=3)
    solver = hrik.Solver(justin)
    q = configurations[0]
    statuses = []
    for k in range(1, 21):
        t = poses[0].copy()
        t[:, 2, 3] += 0.001 * k  # both hands rise 1 mm per solve
        r = solver.solve(t, q, q_previous=q)
        statuses.append(r["status"])
        assert r["status"] in ("solved", "reconfiguration"), (k, r)
        assert r["position_error"] < 1e-6
        if r["status"] == "solved":
            assert r["step"] <= 1.0
        q = r["q"]
    assert "solved" in statuses


def test_inactive_arm_holds_its_joints(justin):
    configurations, poses = valid_configurations(justin, 1, seed=4)
    solver = hrik.Solver(justin)
    q = configurations[0]
    t = poses[0].copy()
    t[0, 2, 3] += 0.005
    t[1] = np.nan  # the second arm inactive
    r = solver.solve(t, q)
    assert r["status"] == "solved", r
    assert np.allclose(justin.forward_kinematics(r["q"])[0], t[0], atol=1e-6)


def test_batch_is_the_same_for_any_thread_count(justin):
    configurations, targets = valid_configurations(justin, 40, seed=5)
    guesses = nearby(configurations, 0.05, seed=6)
    iterative = os.path.join(os.environ["HRIK_TEST_DATA"], "solver_iterative.yaml")
    one = hrik.solve_batch(justin, targets, guesses, config=iterative, threads=1)
    for threads in (2, 3, 0):
        other = hrik.solve_batch(justin, targets, guesses, config=iterative, threads=threads)
        for a, b in zip(one, other):
            assert np.array_equal(a, b)
    status, q, errors = one
    assert status.shape == (len(targets),) and q.shape == (len(targets), justin.num_joints)
    solved = status == hrik.STATUSES.index("solved")
    assert solved.sum() >= 38
    assert np.all(errors[solved, 0] < 1e-6)
    # Each batch result is the single solve's.
    solver = hrik.Solver(justin, iterative)
    for i in range(0, len(targets), 7):
        r = solver.solve(targets[i], guesses[i])
        assert np.array_equal(r["q"], q[i])


def test_batch_rejects_bad_shapes(justin):
    with pytest.raises(ValueError, match="targets"):
        hrik.solve_batch(justin, np.zeros((3, 1, 4, 4)), np.zeros(justin.num_joints))
    with pytest.raises(ValueError, match="q_init"):
        hrik.solve_batch(justin, np.zeros((3, 2, 4, 4)), np.zeros((2, justin.num_joints)))


def random_inside(model, rng, margin=0.1):
    lo, hi = model.joint_limits[:, 0], model.joint_limits[:, 1]
    return rng.uniform(lo + margin, hi - margin)


@pytest.mark.parametrize("algorithm", ["arm-angle", "fixed-joint-1", "fixed-joint-3"])
def test_closed_form_all_branches_reach_the_target_and_contain_q(justin, algorithm):
    rng = np.random.default_rng(7)
    right = justin.arm_names.index("right")
    found = 0
    for _ in range(200):
        q = random_inside(justin, rng)
        target = justin.forward_kinematics(q)[right]
        value, branch = justin.redundancy_value("right", q, algorithm)
        r = justin.closed_form("right", target, q, value, algorithm)
        assert r["q_arm"].shape == (8, 7) and r["q"].shape == (8, justin.num_joints)
        assert r["branch"].shape == (8, 3) and set(np.abs(r["branch"]).ravel()) == {1}
        assert len({tuple(b) for b in r["branch"]}) == 8
        # q's own branch gives back q's arm joints.
        b = [tuple(x) for x in r["branch"]].index(branch)
        if r["status"][b] not in ("solved", "near-singular"):
            continue
        found += 1
        arm_joints = [justin.joint_names.index(n) for n in justin.joint_names if n.startswith("right_")]
        assert np.allclose(np.angle(np.exp(1j * (r["q_arm"][b] - q[arm_joints]))), 0, atol=1e-7)
        # Every solved branch reaches the target exactly (TCP in the model's root frame).
        for k in range(8):
            if r["status"][k] in ("solved", "near-singular"):
                h = justin.forward_kinematics(r["q"][k])[right]
                assert np.allclose(h, target, atol=1e-9), (algorithm, k)
    assert found > 150


def test_feasible_intervals_say_where_the_closed_form_is_feasible():
    lwr = hrik.Model(os.path.join(MODELS, "lwr.yaml"))
    rng = np.random.default_rng(3)
    checked_inside = checked_outside = 0
    for _ in range(100):
        q = random_inside(lwr, rng)
        target = lwr.forward_kinematics(q)[0]
        # The arm angle of an orthogonal shoulder: the whole circle.
        arcs = lwr.feasible_intervals(0, target, q, elbow=1)
        assert len(arcs) == 1 and arcs[0][1] - arcs[0][0] >= 2 * np.pi - 1e-12
        _, branch = lwr.redundancy_value(0, q, "fixed-joint-1")
        arcs = lwr.feasible_intervals(0, target, q, elbow=branch[1], algorithm="fixed-joint-1")
        assert 1 <= len(arcs) <= 2  # q itself is a solution: its joint 1 is feasible
        assert any(inside(q[0], lo, hi) for lo, hi in arcs)
        for v in rng.uniform(-np.pi, np.pi, 20):
            r = lwr.closed_form(0, target, q, v, "fixed-joint-1")
            rows = [k for k in range(8) if r["branch"][k][1] == branch[1]]
            infeasible = all(r["status"][k] == "fixed-joint-infeasible" for k in rows)
            margin = min(abs(np.angle(np.exp(1j * (v - e)))) for lo, hi in arcs for e in (lo, hi))
            if margin < 1e-6:
                continue  # on a boundary: either answer
            if any(inside(v, lo, hi) for lo, hi in arcs):
                assert not infeasible
                checked_inside += 1
            else:
                assert infeasible
                checked_outside += 1
    assert checked_inside > 100 and checked_outside > 100


def inside(v, lo, hi):
    return (v - lo) % (2 * np.pi) <= hi - lo


def test_closed_form_errors(justin):
    q = np.zeros(justin.num_joints)
    target = justin.forward_kinematics(q)[0]
    with pytest.raises(ValueError, match="arm 'middle'"):
        justin.closed_form("middle", target, q, 0.0)
    with pytest.raises(ValueError, match="out of range"):
        justin.closed_form(5, target, q, 0.0)
    with pytest.raises(ValueError, match="algorithm 'elbow-angle'"):
        justin.closed_form(0, target, q, 0.0, "elbow-angle")
    with pytest.raises(ValueError, match="target"):
        justin.closed_form(0, target[:3], q, 0.0)
    with pytest.raises(ValueError, match="elbow"):
        justin.feasible_intervals(0, target, q, elbow=0)
    far = target.copy()
    far[:3, 3] += 10.0
    assert justin.feasible_intervals(0, far, q) == []
    assert set(justin.closed_form(0, far, q, 0.0)["status"]) == {"out-of-reach"}


def test_plan_arm_path_reaches_every_target_within_the_step_bound():
    """One arm along a smooth path of its own TCP poses: every planned configuration reaches its
    target, every step within the bound (the velocity limit over 10 ms, at most 0.1 rad)."""
    lwr = hrik.Model(os.path.join(MODELS, "lwr.yaml"))
    lower, upper = lwr.joint_limits.T
    middle, half = (lower + upper) / 2, (upper - lower) / 2
    t = np.arange(101) * 0.01
    path = middle + 0.4 * half * np.sin(0.5 * t[:, None] + np.arange(lwr.num_joints)[None, :])
    targets = np.array([lwr.forward_kinematics(q)[0] for q in path])
    plan = hrik.plan_arm_path(lwr, "arm", targets[1:], path[0])
    assert plan["q"].shape == (100, lwr.num_joints)
    assert plan["flagged"] == 0 and plan["unreachable"] == 0
    assert plan["largest_step"] <= 1.0 + 1e-9
    for q, target in zip(plan["q"], targets[1:]):
        assert np.allclose(lwr.forward_kinematics(q)[0], target, atol=1e-9)
    with pytest.raises(ValueError):
        hrik.plan_arm_path(lwr, "arm", targets[1:, :3], path[0])
    with pytest.raises(ValueError):
        hrik.plan_arm_path(lwr, "no-such-arm", targets[1:], path[0])
    skewed = targets[1:].copy()
    skewed[5, 0, 0] += 0.5  # not a rotation
    with pytest.raises(ValueError, match="targets\\[5\\]"):
        hrik.plan_arm_path(lwr, "arm", skewed, path[0])


def test_plan_path_moves_the_torso_and_both_arms_within_the_step_bound(justin):
    """Justin's whole body along both hands' TCP poses of a smooth joint path: every planned row
    reaches both targets, every step within the bound; malformed input is refused."""
    lower, upper = justin.joint_limits.T
    solver = hrik.Solver(justin)
    t = np.arange(61) * 0.01
    path = np.repeat(((lower + upper) / 2)[None, :], len(t), axis=0)
    path += 0.2 * np.sin(0.7 * t[:, None] + np.arange(justin.num_joints)[None, :]) * (upper - lower) / 4
    configs = np.array([solver.solve(justin.forward_kinematics(q), q)["q"] for q in path])
    targets = np.array([justin.forward_kinematics(q) for q in configs])
    plan = hrik.plan_path(justin, targets[1:], configs[0])
    assert plan["q"].shape == (60, justin.num_joints)
    assert plan["held"] == 0 and plan["flagged"] == 0
    assert plan["largest_step"] <= 1.0 + 1e-9
    for q, target in zip(plan["q"], targets[1:]):
        assert np.allclose(justin.forward_kinematics(q), target, atol=1e-9)
    with pytest.raises(ValueError):
        hrik.plan_path(justin, targets[1:, 0], configs[0])
    with pytest.raises(ValueError):
        hrik.plan_path(justin, targets[1:], configs[0][:5])
    skewed = targets[1:].copy()
    skewed[7, 1, 0, 0] += 0.5  # not a rotation
    with pytest.raises(ValueError, match="targets\\[7\\]\\[1\\]"):
        hrik.plan_path(justin, skewed, configs[0])


def test_plan_arm_path_along_a_torso_path(justin):
    """Justin's left arm along a path whose torso moves: with q_path, every planned configuration
    (q_path's torso, the planned arm) reaches its target."""
    lower, upper = justin.joint_limits.T
    solver = hrik.Solver(justin)
    left = justin.arm_names.index("left")
    t = np.arange(51) * 0.01
    path = np.repeat(((lower + upper) / 2)[None, :], len(t), axis=0)
    path[:, 0] += 0.2 * np.sin(t)  # the first torso joint moves
    # Valid configurations along it (passive joints coupled), and their left TCPs.
    configs = np.array([solver.solve(justin.forward_kinematics(q), q)["q"] for q in path])
    targets = np.array([justin.forward_kinematics(q)[left] for q in configs])
    plan = hrik.plan_arm_path(justin, "left", targets[1:], configs[0], q_path=configs[1:])
    assert plan["unreachable"] == 0
    for q, target in zip(plan["q"], targets[1:]):
        assert np.allclose(justin.forward_kinematics(q)[left], target, atol=1e-9)
    with pytest.raises(ValueError):
        hrik.plan_arm_path(justin, "left", targets[1:], configs[0], q_path=configs)
