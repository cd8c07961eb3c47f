#include "pose_line.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace hrik::tools {

namespace {
constexpr const char* kArmFormat = "x y z qw qx qy qz";
}  // namespace

bool isBlankOrComment(const std::string& line) {
  for (const char c : line) {
    if (c == '#') return true;
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

std::vector<std::string> lineTokens(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream in(line.substr(0, line.find('#')));
  for (std::string t; in >> t;) tokens.push_back(t);
  return tokens;
}

bool parseNumberToken(const std::string& token, double* out, std::string* error) {
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || end != token.c_str() + token.size()) {  // a NUL inside ends strtod early
    *error = "'" + token + "' is not a number";
    return false;
  }
  if (!std::isfinite(v)) {  // strtod reads "nan", "inf" and 1e999
    *error = "'" + token + "' is not a finite number";
    return false;
  }
  *out = v;
  return true;
}

bool parseArmPoses(const Model& m, const std::vector<std::string>& tokens, std::size_t* next, ArmPoses* out,
                   std::string* error) {
  ArmPoses r;
  std::size_t i = *next;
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
      if (!parseNumberToken(tokens[i], &v[k], &e)) {
        *error = arm + ": " + e;
        return false;
      }
    }
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (!(std::abs(q.norm() - 1.0) <= kQuaternionTolerance)) {
      std::ostringstream s;
      s.precision(10);
      s << arm << ": the quaternion (qw qx qy qz) has norm " << q.norm() << ", not 1 (to " << kQuaternionTolerance
        << ")";
      *error = s.str();
      return false;
    }
    r.active[a] = true;
    r.pose[a].p = Eigen::Vector3d(v[0], v[1], v[2]);
    r.pose[a].R = q.normalized().toRotationMatrix();  // orthonormal to rounding, as the solvers require
  }
  *next = i;
  *out = r;
  return true;
}

}  // namespace hrik::tools
