#include "target_line.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace hrik::batch {

namespace {

constexpr const char* kArmFormat = "x y z qw qx qy qz";

bool number(const std::string& token, double* out, std::string* error) {
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0') {
    *error = "'" + token + "' is not a number";
    return false;
  }
  if (!std::isfinite(v)) {  // strtod reads "nan" and "inf"
    *error = "'" + token + "' is not a finite number";
    return false;
  }
  *out = v;
  return true;
}

}  // namespace

bool isBlankOrComment(const std::string& line) {
  for (const char c : line) {
    if (c == '#') return true;
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

bool parseTargetLine(const Model& m, const std::string& line, TargetLine* out, std::string* error) {
  std::vector<std::string> tokens;
  {
    std::istringstream in(line.substr(0, line.find('#')));  // a trailing comment is allowed too
    for (std::string t; in >> t;) tokens.push_back(t);
  }
  TargetLine r;
  size_t i = 0;
  for (int a = 0; a < m.num_arms; ++a) {
    const std::string arm = "arm '" + std::string(m.arms[a].name.view()) + "'";
    if (i < tokens.size() && tokens[i] == "-") {
      ++i;
      continue;
    }
    double v[7];
    for (int k = 0; k < 7; ++k, ++i) {
      if (i >= tokens.size() || tokens[i] == "-" || tokens[i] == "init") {
        *error = arm + ": expected 7 numbers (" + kArmFormat + ") or '-', got " + std::to_string(k);
        return false;
      }
      std::string e;
      if (!number(tokens[i], &v[k], &e)) {
        *error = arm + ": " + e;
        return false;
      }
    }
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (!(std::abs(q.norm() - 1.0) <= kQuaternionTolerance)) {
      std::ostringstream s;
      s.precision(10);
      s << arm << ": the quaternion (qw qx qy qz) has norm " << q.norm() << ", not 1 (to "
        << kQuaternionTolerance << ")";
      *error = s.str();
      return false;
    }
    r.active[a] = true;
    r.target[a].p = Eigen::Vector3d(v[0], v[1], v[2]);
    r.target[a].R = q.normalized().toRotationMatrix();  // orthonormal to rounding, as the solvers require
  }
  if (i < tokens.size() && tokens[i] == "init") {
    ++i;
    const size_t given = tokens.size() - i;
    if (given != static_cast<size_t>(m.num_joints)) {
      *error = "expected " + std::to_string(m.num_joints) + " joint values after 'init' (all joints, passive included), got " +
               std::to_string(given);
      return false;
    }
    for (int j = 0; j < m.num_joints; ++j, ++i) {
      std::string e;
      if (!number(tokens[i], &r.q_init[j], &e)) {
        *error = "init joint " + std::to_string(j) + " '" + std::string(m.joints[j].name.view()) + "': " + e;
        return false;
      }
    }
    r.has_init = true;
  }
  if (i < tokens.size()) {
    *error = "unexpected '" + tokens[i] + "' after the " + std::to_string(m.num_arms) +
             " arm target(s) (expected 'init' or the end of the line)";
    return false;
  }
  *out = r;
  return true;
}

}  // namespace hrik::batch
