#pragma once
// hrik_batch --plan / --plan-arm: the targets file as one path, planned at
// once (hrik/plan/whole_body_path_planner.h, hrik/plan/arm_path_planner.h),
// and --make-path: a path file to plan (docs/batch.md).
#include <cstdint>
#include <cstdio>
#include <functional>
#include <istream>
#include <string>

#include "hrik/model/model.h"
#include "hrik/solve/continuity.h"
#include "hrik/solve/solver.h"

namespace hrik::batch {

// Plans along the target lines of `in` (named in_name in messages): the
// whole robot (planned < 0: every line gives every arm a pose), or arm
// `planned` alone (its pose on every line, '-' for the others, which hold).
// Writes one result line per target line to the output that open_output
// opens once the input is read and accepted, after its header. The first
// line's 'init' is the start (passive joints coupled): the first step is
// from it; without one the plan starts where it suits the path, from the
// middle configuration. Malformed lines (and lines whose poses do not fit
// the plan, or an 'init' after the first target) are reported on standard
// error and get a 'malformed' result; they are not part of the path.
// Returns 0 if every line was planned within the step bound, 1 otherwise,
// 2 (nothing written) for more targets than are planned at once.
int planPath(const Model& m, const SolverSettings& settings, int planned, std::istream& in, const std::string& in_name,
             const std::function<FILE*()>& open_output);

// Writes a tame path (hrik/workloads/tracking_paths.h) of `seconds` at the
// continuity's period as target lines: every arm's TCP along the whole
// path (planned < 0), or arm `planned`'s with the other joints held at the
// path's first configuration ('-' for the other arms). The first line
// carries 'init', the path's first configuration.
void makePath(const Model& m, int planned, const Continuity& c, double seconds, std::uint64_t seed, FILE* out);

}  // namespace hrik::batch
