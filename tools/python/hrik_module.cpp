// The Python module `hrik` (docs/python.md): a model and a solver
// configuration from files, forward kinematics, single solves (cold or
// tracking a previous command) and a batch solve over NumPy arrays that
// releases the GIL and runs one Solver per thread. Poses cross as 4 x 4
// homogeneous matrices, one per arm in the model's arm order; an arm whose
// matrix is all NaN is inactive (it holds its joints). Per arm: the closed
// form on all eight branches and the feasible intervals of its redundancy
// parameter, and one arm planned along a whole path of targets known ahead.
// Loader errors become hrik.LoadError with the loader's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "hrik/loader/model_loader.h"
#include "hrik/loader/solver_config.h"
#include "hrik/model/kinematics.h"
#include "hrik/model/validity.h"
#include "hrik/plan/arm_path_planner.h"
#include "hrik/plan/whole_body_path_planner.h"
#include "hrik/solve/solver.h"
#include "hrik/srs/analysis.h"
#include "hrik/srs/closed_form.h"
#include "parallel_for.h"

namespace py = pybind11;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

struct LoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PyModel {
  std::unique_ptr<hrik::Model> model;
};

PyModel loadModel(const std::string& path) {
  hrik::LoadError err;
  std::unique_ptr<hrik::Model> m = hrik::loadModel(path, &err);
  if (!m) throw LoadError(err.what());
  return PyModel{std::move(m)};
}

hrik::SolverSettings loadSettings(const hrik::Model& m, const std::string& config) {
  hrik::SolverConfig c;
  hrik::LoadError err;
  if (!config.empty() && !hrik::loadSolverConfig(config, &c, &err)) throw LoadError(err.what());
  hrik::SolverSettings s;
  if (!hrik::toSolverSettings(c, m, &s, &err)) throw LoadError(err.what());
  return s;
}

// An argument as a C-contiguous float64 array: itself when it is one already
// (no NumPy conversion call: most of a single solve's binding cost), else
// converted as pybind11's forcecast does.
Array asArray(const py::handle& h) {
  if (Array::check_(h)) return py::reinterpret_borrow<Array>(h);
  Array a = Array::ensure(h);
  if (!a) throw py::error_already_set();
  return a;
}

void checkShape(const Array& a, std::initializer_list<py::ssize_t> shape, const char* what) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  py::ssize_t i = 0;
  for (auto it = shape.begin(); ok && it != shape.end(); ++it, ++i) ok = a.shape(i) == *it;
  if (!ok) {
    std::string s = std::string(what) + ": expected shape (";
    i = 0;
    for (const py::ssize_t d : shape) s += (i++ ? ", " : "") + std::to_string(d);
    throw py::value_error(s + ")");
  }
}

// Targets of one solve from num_arms consecutive 4 x 4 matrices (row-major).
struct Targets {
  std::array<hrik::Pose<double>, hrik::kMaxArms> pose{};
  std::array<const hrik::Pose<double>*, hrik::kMaxArms> ptr{};
};
// A pose from a 4 x 4 homogeneous matrix, row-major.
hrik::Pose<double> poseFromMatrix(const double* h) {
  hrik::Pose<double> p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.R(r, c) = h[4 * r + c];
    p.p[r] = h[4 * r + 3];
  }
  return p;
}

void readTargets(const hrik::Model& m, const double* t, Targets* out) {
  for (int a = 0; a < m.num_arms; ++a) {
    const double* h = t + 16 * a;
    bool all_nan = true;
    for (int i = 0; i < 16; ++i) all_nan = all_nan && std::isnan(h[i]);
    if (all_nan) {
      out->ptr[a] = nullptr;
      continue;
    }
    out->pose[a] = poseFromMatrix(h);
    out->ptr[a] = &out->pose[a];
  }
}

hrik::Pose<double> readPose(const Array& h) {
  checkShape(h, {4, 4}, "target");
  return poseFromMatrix(h.data());
}

// An arm by name or index into arm_names.
int armIndex(const hrik::Model& m, const py::object& arm) {
  int a = -1;
  if (py::isinstance<py::str>(arm)) {
    a = m.findArm(arm.cast<std::string>());
    if (a < 0) throw py::value_error("arm '" + arm.cast<std::string>() + "': not an arm of " + std::string(m.name.view()));
  } else {
    a = arm.cast<int>();
    if (a < 0 || a >= m.num_arms) throw py::value_error("arm " + std::to_string(a) + ": out of range");
  }
  return a;
}

hrik::ArmAlgorithm algorithmFromName(const std::string& name) {
  for (hrik::ArmAlgorithm a : hrik::kAllArmAlgorithms)
    if (name == hrik::toString(a)) return a;
  throw py::value_error("algorithm '" + name + "': one of arm-angle, fixed-joint-1, fixed-joint-2, fixed-joint-3");
}

// The arm's base frame at the configuration q (all joints, as given: like
// forward_kinematics, no passive coupling applied).
hrik::Pose<double> armBase(const hrik::Model& m, int arm, const Array& q) {
  checkShape(q, {m.num_joints}, "q");
  hrik::LinkFrames<double> frames;
  hrik::forwardKinematics(m, q.data(), frames.data());
  return frames[m.arms[arm].base_link];
}

py::array_t<double> poseMatrix(const hrik::Pose<double>& p) {
  py::array_t<double> h({4, 4});
  auto v = h.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v(r, c) = r < 3 ? (c < 3 ? p.R(r, c) : p.p[r]) : (c == 3 ? 1.0 : 0.0);
  return h;
}

py::array_t<double> jointArray(const hrik::JointVector<double>& q, int n) {
  py::array_t<double> a(n);
  std::copy(q.begin(), q.begin() + n, a.mutable_data());
  return a;
}

// The result's keys and status strings, made once: building them per call
// was a third of the binding's cost over the C++ call.
struct ResultKeys {
  py::str status{"status"}, q{"q"}, iterations{"iterations"}, restarts{"restarts"},
      restarts_allowed{"restarts_allowed"}, step{"step"},
      position_error{"position_error"}, rotation_error{"rotation_error"}, solve_time_us{"solve_time_us"};
  std::vector<py::str> status_names;
  ResultKeys() {
    for (int i = 0; i <= static_cast<int>(hrik::SolveStatus::kInvalidInput); ++i)
      status_names.emplace_back(hrik::toString(static_cast<hrik::SolveStatus>(i)));
  }
};
const ResultKeys& resultKeys() {
  static const ResultKeys* keys = new ResultKeys();  // never destroyed: Python objects outlive no interpreter
  return *keys;
}

py::dict resultDict(const hrik::SolveResult& r, int n) {
  const ResultKeys& k = resultKeys();
  py::dict d;
  const auto s = static_cast<std::size_t>(r.status);
  d[k.status] = s < k.status_names.size() ? k.status_names[s] : py::str(hrik::toString(r.status));
  d[k.q] = jointArray(r.q, n);
  d[k.iterations] = r.iterations;
  d[k.restarts] = r.restarts;
  d[k.restarts_allowed] = r.restarts_allowed;
  d[k.step] = r.step;
  d[k.position_error] = r.report.position_error;
  d[k.rotation_error] = r.report.rotation_error;
  d[k.solve_time_us] = static_cast<double>(r.solve_time.count()) * 1e-3;
  return d;
}

class PySolver {
 public:
  PySolver(const PyModel& m, const std::string& config)
      : model_(*m.model), solver_(model_, loadSettings(model_, config)) {
    if (!solver_.valid()) throw py::value_error("no solver covers model '" + std::string(model_.name.view()) + "'");
  }

  py::dict solve(const py::handle& targets_arg, const py::handle& q_init_arg, const py::handle& q_previous_arg) {
    const int n = model_.num_joints;
    const Array targets = asArray(targets_arg), q_init = asArray(q_init_arg);
    checkShape(targets, {model_.num_arms, 4, 4}, "targets");
    checkShape(q_init, {n}, "q_init");
    Array q_previous;
    if (!q_previous_arg.is_none()) {
      q_previous = asArray(q_previous_arg);
      checkShape(q_previous, {n}, "q_previous");
    }
    Targets t;
    readTargets(model_, targets.data(), &t);
    const hrik::SolveResult& r =
        solver_.solve(t.ptr.data(), q_init.data(), q_previous_arg.is_none() ? nullptr : q_previous.data());
    return resultDict(r, n);
  }

 private:
  const hrik::Model& model_;
  hrik::Solver solver_;
};

// The rows of targets shaped N x num_arms x 4 x 4 (every arm's TCP pose
// per row), or ValueError.
py::ssize_t targetRows(const hrik::Model& m, const Array& targets) {
  if (targets.ndim() != 4) throw py::value_error("targets: expected shape (N, num_arms, 4, 4)");
  const py::ssize_t count = targets.shape(0);
  checkShape(targets, {count, m.num_arms, 4, 4}, "targets");
  return count;
}

// Solves targets[i] from q_init[i] (or one q_init for all) on `threads`
// threads, one Solver each, without the GIL. Each solve depends only on its
// own inputs, so the results are the same for any thread count.
py::tuple solveBatch(const PyModel& pm, const Array& targets, const Array& q_init, const std::string& config,
                     int threads) {
  const hrik::Model& m = *pm.model;
  const int n = m.num_joints;
  const py::ssize_t count = targetRows(m, targets);
  const bool one_init = q_init.ndim() == 1;
  if (one_init) checkShape(q_init, {n}, "q_init"); else checkShape(q_init, {count, n}, "q_init");
  const hrik::SolverSettings settings = loadSettings(m, config);
  const int workers = hrik::tools::workerCount(threads);

  py::array_t<double> q_out({count, static_cast<py::ssize_t>(n)});
  py::array_t<std::int8_t> status_out(count);
  py::array_t<double> error_out({count, static_cast<py::ssize_t>(2)});
  double* q = q_out.mutable_data();
  std::int8_t* status = status_out.mutable_data();
  double* error = error_out.mutable_data();
  const double* t = targets.data();
  const double* init = q_init.data();
  {
    py::gil_scoped_release release;
    std::vector<std::unique_ptr<hrik::Solver>> solvers;
    for (int w = 0; w < workers; ++w) solvers.push_back(std::make_unique<hrik::Solver>(m, settings));
    if (!solvers.front()->valid()) throw std::invalid_argument("no solver covers this model");
    hrik::tools::parallelFor(workers, static_cast<std::size_t>(count), [&](int w, std::size_t i) {
      Targets ti;
      readTargets(m, t + i * 16 * static_cast<std::size_t>(m.num_arms), &ti);
      const hrik::SolveResult& r =
          solvers[static_cast<std::size_t>(w)]->solve(ti.ptr.data(), one_init ? init : init + i * static_cast<std::size_t>(n));
      for (int j = 0; j < n; ++j) q[i * static_cast<std::size_t>(n) + j] = r.q[j];
      status[i] = static_cast<std::int8_t>(r.status);
      error[2 * i] = r.report.position_error;
      error[2 * i + 1] = r.report.rotation_error;
    });
  }
  return py::make_tuple(status_out, q_out, error_out);
}

// One arm planned along targets (N x 4 x 4) known ahead, the rest of the
// robot where q puts it (hrik/plan/arm_path_planner.h), without the GIL.
py::dict planArmPath(const PyModel& pm, const py::object& arm, const Array& targets, const Array& q, bool start_at_q,
                     const std::string& config, int arm_angles, const py::object& q_path_arg) {
  const hrik::Model& m = *pm.model;
  const int a = armIndex(m, arm);
  const int n = m.num_joints;
  if (targets.ndim() != 3) throw py::value_error("targets: expected shape (N, 4, 4)");
  const py::ssize_t count = targets.shape(0);
  checkShape(targets, {count, 4, 4}, "targets");
  checkShape(q, {n}, "q");
  if (arm_angles < 8 || arm_angles > 100000) throw py::value_error("arm_angles: in [8, 100000]");
  Array q_path;
  if (!q_path_arg.is_none()) {
    q_path = asArray(q_path_arg);
    checkShape(q_path, {count, n}, "q_path");
  }
  const double* placement = q_path_arg.is_none() ? nullptr : q_path.data();
  const hrik::SolverSettings settings = loadSettings(m, config);
  std::vector<hrik::Pose<double>> poses(static_cast<std::size_t>(count));
  for (py::ssize_t i = 0; i < count; ++i) {
    poses[i] = poseFromMatrix(targets.data() + 16 * i);
    if (!hrik::isValidTarget(poses[i]))
      throw py::value_error("targets[" + std::to_string(i) + "]: not a pose (finite, a rotation to 1e-9)");
  }
  for (int j = 0; j < n; ++j)
    if (!std::isfinite(q.data()[j])) throw py::value_error("q: joint " + std::to_string(j) + " is not finite");
  std::vector<hrik::ArmJoints> plan(static_cast<std::size_t>(count));
  hrik::ArmPathPlanResult r;
  {
    py::gil_scoped_release release;
    hrik::ArmPathPlanOptions o;
    o.arm_angles = arm_angles;
    hrik::ArmPathPlanner planner(static_cast<int>(count), o);
    r = planner.plan(m, a, settings.continuity, q.data(), start_at_q, poses.data(), static_cast<int>(count),
                     plan.data(), placement);
  }
  py::array_t<double> q_out({count, static_cast<py::ssize_t>(n)});
  for (py::ssize_t i = 0; i < count; ++i) {
    double* row = q_out.mutable_data() + i * n;
    const double* place = placement ? placement + i * n : q.data();
    std::copy(place, place + n, row);
    for (int k = 0; k < hrik::kArmJoints; ++k) row[m.arms[a].joint[k]] = plan[i][k];
  }
  py::dict d;
  d["q"] = q_out;
  d["flagged"] = r.flagged;
  d["unreachable"] = r.unreachable;
  d["largest_step"] = r.largest_step;
  d["refinement_saturated"] = r.refinement_saturated;
  return d;
}

// The whole robot planned along targets (N x num_arms x 4 x 4) known ahead
// (hrik/plan/whole_body_path_planner.h), without the GIL.
py::dict planPath(const PyModel& pm, const Array& targets, const Array& q, bool start_at_q, const std::string& config,
                  int arm_angles) {
  const hrik::Model& m = *pm.model;
  const int n = m.num_joints;
  const py::ssize_t count = targetRows(m, targets);
  checkShape(q, {n}, "q");
  if (arm_angles < 8 || arm_angles > 100000) throw py::value_error("arm_angles: in [8, 100000]");
  for (int j = 0; j < n; ++j)
    if (!std::isfinite(q.data()[j])) throw py::value_error("q: joint " + std::to_string(j) + " is not finite");
  const hrik::SolverSettings settings = loadSettings(m, config);
  std::vector<hrik::Pose<double>> poses(static_cast<std::size_t>(count) * m.num_arms);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    poses[i] = poseFromMatrix(targets.data() + 16 * i);
    if (!hrik::isValidTarget(poses[i]))
      throw py::value_error("targets[" + std::to_string(i / m.num_arms) + "][" + std::to_string(i % m.num_arms) +
                            "]: not a pose (finite, a rotation to 1e-9)");
  }
  py::array_t<double> q_out({count, static_cast<py::ssize_t>(n)});
  double* out = q_out.mutable_data();
  hrik::WholeBodyPathPlanResult r;
  {
    py::gil_scoped_release release;
    hrik::WholeBodyPathPlanOptions o;
    o.arm.arm_angles = arm_angles;
    hrik::WholeBodyPathPlanner planner(m, settings, static_cast<int>(count), o);
    r = planner.plan(q.data(), start_at_q, poses.data(), static_cast<int>(count), out);
  }
  py::dict d;
  d["q"] = q_out;
  d["flagged"] = r.flagged;
  d["held"] = r.held;
  d["largest_step"] = r.largest_step;
  d["stream_held"] = r.stream_held;
  d["placement_gaps"] = r.placement.gaps;
  d["placement_blended"] = r.placement.blended;
  d["refinement_saturated"] = r.refinement_saturated;
  return d;
}

}  // namespace

PYBIND11_MODULE(hrik, mod) {
  mod.doc() = "Real-time inverse kinematics for highly redundant robots (docs/python.md)";
  py::register_exception<LoadError>(mod, "LoadError", PyExc_ValueError);

  py::list statuses;
  for (auto s : {hrik::SolveStatus::kSolved, hrik::SolveStatus::kReconfiguration, hrik::SolveStatus::kNoValidSolution,
                 hrik::SolveStatus::kOutOfReach, hrik::SolveStatus::kInvalidInput})
    statuses.append(hrik::toString(s));
  mod.attr("STATUSES") = statuses;  // solve_batch's status codes index this list

  py::class_<PyModel>(mod, "Model")
      .def(py::init(&loadModel), py::arg("path"), "Loads a robot sidecar YAML and its URDF.")
      .def_property_readonly("name", [](const PyModel& m) { return std::string(m.model->name.view()); })
      .def_property_readonly("num_joints", [](const PyModel& m) { return m.model->num_joints; })
      .def_property_readonly("joint_names",
                             [](const PyModel& m) {
                               std::vector<std::string> v;
                               for (int j = 0; j < m.model->num_joints; ++j) v.emplace_back(m.model->joints[j].name.view());
                               return v;
                             })
      .def_property_readonly("arm_names",
                             [](const PyModel& m) {
                               std::vector<std::string> v;
                               for (int a = 0; a < m.model->num_arms; ++a) v.emplace_back(m.model->arms[a].name.view());
                               return v;
                             })
      .def_property_readonly("joint_limits",
                             [](const PyModel& pm) {
                               const hrik::Model& m = *pm.model;
                               py::array_t<double> l({static_cast<py::ssize_t>(m.num_joints), py::ssize_t{2}});
                               for (int j = 0; j < m.num_joints; ++j) {
                                 l.mutable_at(j, 0) = m.joints[j].lower;
                                 l.mutable_at(j, 1) = m.joints[j].upper;
                               }
                               return l;
                             },
                             "Static limits (num_joints x 2: lower, upper); variable limits narrow them.")
      .def(
          "forward_kinematics",
          [](const PyModel& pm, const Array& q) {
            const hrik::Model& m = *pm.model;
            checkShape(q, {m.num_joints}, "q");
            hrik::LinkFrames<double> frames;
            hrik::forwardKinematics(m, q.data(), frames.data());
            py::array_t<double> out({static_cast<py::ssize_t>(m.num_arms), py::ssize_t{4}, py::ssize_t{4}});
            for (int a = 0; a < m.num_arms; ++a) {
              const py::array_t<double> h = poseMatrix(frames[m.arms[a].tcp_link]);
              std::copy(h.data(), h.data() + 16, out.mutable_data() + 16 * a);
            }
            return out;
          },
          py::arg("q"), "Every arm's TCP pose (num_arms x 4 x 4) at the joints q (all joints, model order).")
      .def(
          "closed_form",
          [](const PyModel& pm, const py::object& arm, const Array& target, const Array& q, double value,
             const std::string& algorithm) {
            const hrik::Model& m = *pm.model;
            const int a = armIndex(m, arm);
            const hrik::Arm& ar = m.arms[a];
            std::array<hrik::ArmSolution<double>, hrik::kNumArmBranches> sol;
            hrik::solveArmAllBranches(ar.geometry, armBase(m, a, q), readPose(target), algorithmFromName(algorithm),
                                      value, sol);
            py::array_t<double> q_arm({py::ssize_t{hrik::kNumArmBranches}, py::ssize_t{hrik::kArmJoints}});
            py::array_t<double> q_all({py::ssize_t{hrik::kNumArmBranches}, static_cast<py::ssize_t>(m.num_joints)});
            py::array_t<int> branch({py::ssize_t{hrik::kNumArmBranches}, py::ssize_t{3}});
            std::vector<std::string> status;
            for (int b = 0; b < hrik::kNumArmBranches; ++b) {
              const hrik::ArmBranch br = hrik::ArmBranch::fromIndex(b);
              branch.mutable_at(b, 0) = br.shoulder;
              branch.mutable_at(b, 1) = br.elbow;
              branch.mutable_at(b, 2) = br.wrist;
              status.emplace_back(hrik::toString(sol[b].status));
              for (int j = 0; j < m.num_joints; ++j) q_all.mutable_at(b, j) = q.at(j);
              for (int k = 0; k < hrik::kArmJoints; ++k) {
                q_arm.mutable_at(b, k) = sol[b].q[k];
                q_all.mutable_at(b, ar.joint[k]) = sol[b].q[k];
              }
            }
            py::dict d;
            d["status"] = status;
            d["branch"] = branch;
            d["q_arm"] = q_arm;
            d["q"] = q_all;
            return d;
          },
          py::arg("arm"), py::arg("target"), py::arg("q"), py::arg("value"), py::arg("algorithm") = "arm-angle",
          "The arm's closed form on all 8 branches for a TCP target (4 x 4, the model's root frame) with the "
          "redundancy parameter at `value` (the arm angle, or the fixed joint's angle), the arm's base where the "
          "joints q put it. A dict: status (8 strings: solved, near-singular, out-of-reach, "
          "fixed-joint-infeasible, wrist-infeasible), branch (8 x 3 signs: shoulder, elbow, wrist), q_arm (8 x 7) "
          "and q (8 x num_joints: q with the arm's joints replaced). Joint limits are not applied.")
      .def(
          "feasible_intervals",
          [](const PyModel& pm, const py::object& arm, const Array& target, const Array& q, int elbow,
             const std::string& algorithm) {
            const hrik::Model& m = *pm.model;
            const int a = armIndex(m, arm);
            if (elbow != 1 && elbow != -1) throw py::value_error("elbow: 1 or -1");
            const hrik::SrsGeometry& g = m.arms[a].geometry;
            const hrik::FeasibleSet f = hrik::feasibleSet(
                g, hrik::prepareArmTarget(g, armBase(m, a, q), readPose(target)), elbow, algorithmFromName(algorithm));
            std::vector<std::pair<double, double>> out;
            for (int i = 0; i < f.count; ++i)
              out.emplace_back(f.interval[i].centre - f.interval[i].half_width,
                               f.interval[i].centre + f.interval[i].half_width);
            return out;
          },
          py::arg("arm"), py::arg("target"), py::arg("q"), py::arg("elbow") = 1, py::arg("algorithm") = "arm-angle",
          "Where the redundancy parameter may lie for this target and elbow sign (the shoulder subproblem "
          "solvable): up to two arcs (lower, upper), radians, upper - lower at most 2 pi (an arc may cross "
          "+-pi); [] when no value works or the target is out of reach. The arm angle of an orthogonal "
          "shoulder: the whole circle. Joint limits are not applied.")
      .def(
          "redundancy_value",
          [](const PyModel& pm, const py::object& arm, const Array& q, const std::string& algorithm) {
            const hrik::Model& m = *pm.model;
            const int a = armIndex(m, arm);
            checkShape(q, {m.num_joints}, "q");
            std::array<double, hrik::kArmJoints> qa{};
            for (int k = 0; k < hrik::kArmJoints; ++k) qa[k] = q.at(m.arms[a].joint[k]);
            const hrik::ArmBranch b = hrik::branchOf(m.arms[a].geometry, algorithmFromName(algorithm), qa.data());
            return py::make_tuple(
                hrik::redundancyValueOf(m.arms[a].geometry, algorithmFromName(algorithm), qa.data()),
                py::make_tuple(b.shoulder, b.elbow, b.wrist));
          },
          py::arg("arm"), py::arg("q"), py::arg("algorithm") = "arm-angle",
          "The arm's redundancy parameter at q (the arm angle, or the fixed joint) and the branch (shoulder, "
          "elbow, wrist signs) q lies on: the closed form at that value returns q's arm joints on that branch.");

  py::class_<PySolver>(mod, "Solver")
      .def(py::init<const PyModel&, const std::string&>(), py::arg("model"), py::arg("config") = "",
           py::keep_alive<1, 2>(), "The model's solver with a solver configuration file (default: built-in defaults).")
      .def("solve", &PySolver::solve, py::arg("targets"), py::arg("q_init"), py::arg("q_previous") = py::none(),
           "Solves the targets (num_arms x 4 x 4; an all-NaN matrix holds that arm) from q_init; given "
           "q_previous, tracks it (every joint within its step bound, or status 'reconfiguration').");

  mod.def("plan_arm_path", &planArmPath, py::arg("model"), py::arg("arm"), py::arg("targets"), py::arg("q"),
          py::arg("start_at_q") = true, py::arg("config") = "", py::arg("arm_angles") = 720,
          py::arg("q_path") = py::none(),
          "Plans one arm (name or index) along targets (N x 4 x 4, its TCP poses, known ahead), the rest of the "
          "robot where q (num_joints) puts it, or per target where q_path (N x num_joints, e.g. a torso's path; "
          "the arm's own columns ignored) does: the joint path with the fewest steps beyond the step bound, then "
          "the smoothest (docs/tracking.md, 'Planning a path known ahead'). With start_at_q the first step is "
          "from q's arm joints. A dict: q (N x num_joints: q, or q_path's rows, with the arm's joints planned), "
          "flagged (steps "
          "beyond the bound), unreachable (targets held: no solution within the limits), largest_step (over its "
          "bound), refinement_saturated. Seconds for thousands of targets: not for a real-time loop.");
  mod.def("plan_path", &planPath, py::arg("model"), py::arg("targets"), py::arg("q"), py::arg("start_at_q") = true,
          py::arg("config") = "", py::arg("arm_angles") = 720,
          "Plans the whole robot along targets (N x num_arms x 4 x 4, every arm's TCP pose, known ahead): the "
          "joints that place the arms (a torso) by a stream of solves blended across its holds and jumps, then "
          "each arm along them as plan_arm_path does (docs/tracking.md, 'Planning a whole robot'). With "
          "start_at_q the first step is from q; without, q is only the first guess. A dict: q (N x num_joints), "
          "flagged (steps beyond the bound), held (arm targets held: no solution within the limits), "
          "largest_step (over its bound), stream_held, placement_gaps, placement_blended, "
          "refinement_saturated. Seconds for thousands of targets: not for a real-time loop.");
  mod.def("solve_batch", &solveBatch, py::arg("model"), py::arg("targets"), py::arg("q_init"), py::arg("config") = "",
          py::arg("threads") = 0,
          "Solves targets[i] (N x num_arms x 4 x 4) from q_init[i] (N x num_joints, or one vector for all) on "
          "`threads` threads (0: every core) without the GIL; returns (status codes into STATUSES, q, "
          "[position_error, rotation_error]), the same for any thread count.");
}
