#pragma once
// hrik_batch --plan-arm: the targets file as one arm's path, planned at once
// (hrik/plan/arm_path_planner.h), and --make-path: a path file to plan
// (docs/batch.md).
#include <cstdint>
#include <cstdio>
#include <functional>
#include <istream>
#include <string>

#include "hrik/model/model.h"
#include "hrik/solve/continuity.h"

namespace hrik::batch {

// Plans arm `arm` along the target lines of `in` (named in_name in
// messages) and writes one result line per target line to the output that
// open_output opens once the input is read and accepted, after its header. The first line's 'init' is the start (passive joints coupled):
// the first step is from its arm joints; without one the plan starts where
// it suits the path, the other joints at the middle configuration.
// Malformed lines (and lines that give another arm a pose, no pose to the
// planned arm, or an 'init' after the first target) are reported on
// standard error and get a 'malformed' result; they are not part of the
// path. Returns 0 if every line was planned within the step bound, 1
// otherwise, 2 (nothing written) for more targets than are planned at once.
int planArmPath(const Model& m, int arm, const Continuity& c, std::istream& in, const std::string& in_name,
                const std::function<FILE*()>& open_output);

// Writes a tame path (hrik/workloads/tracking_paths.h) of `seconds` at the
// continuity's period for arm `arm`, the other joints held at the path's
// first configuration, as target lines ('-' for the other arms); the first
// carries 'init', the path's first configuration.
void makeArmPath(const Model& m, int arm, const Continuity& c, double seconds, std::uint64_t seed, FILE* out);

}  // namespace hrik::batch
