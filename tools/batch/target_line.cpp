#include "target_line.h"

namespace hrik::batch {

bool parseTargetLine(const Model& m, const std::string& line, TargetLine* out, std::string* error) {
  const std::vector<std::string> tokens = tools::lineTokens(line);  // a trailing comment is allowed too
  TargetLine r;
  std::size_t i = 0;
  tools::ArmPoses arms;
  if (!tools::parseArmPoses(m, tokens, &i, &arms, error)) return false;
  r.target = arms.pose;
  r.active = arms.active;
  if (i < tokens.size() && tokens[i] == "init") {
    ++i;
    const std::size_t given = tokens.size() - i;
    if (given != static_cast<std::size_t>(m.num_joints)) {
      *error = "expected " + std::to_string(m.num_joints) + " joint values after 'init' (all joints, passive included), got " +
               std::to_string(given);
      return false;
    }
    for (int j = 0; j < m.num_joints; ++j, ++i) {
      std::string e;
      if (!tools::parseNumberToken(tokens[i], &r.q_init[j], &e)) {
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
