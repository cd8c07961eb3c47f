#pragma once
// The encoders of tcp_targets_t and tcp_path_t, next to their decoders
// (wire_messages.h): what every sender of targets (the daemon's demo,
// hrik_target_sender, hrik_tracking_client) fills in.
// Not for the real-time threads: the generated type holds vectors and
// strings (filling the same message again reuses their storage).
#include <cstdint>

#include "hrik/model/model.h"
#include "hrik_lcm/tcp_path_t.hpp"
#include "hrik_lcm/tcp_targets_t.hpp"

namespace hrik::rt {

// One target per arm of the model, in its order: poses[a] in the root frame,
// active[a] (null: every arm active); seq and utime (microseconds) as the
// message defines them; no solver budget of its own (0: as configured).
void encodeTargets(const Model& model, const Pose<double>* poses, const bool* active, std::int64_t seq,
                   std::int64_t utime_us, hrik_lcm::tcp_targets_t& msg);

// A path of n targets for every arm of the model, in its order: target t of
// arm a at poses[t * num_arms + a]; one target every period_us.
void encodePath(const Model& model, const Pose<double>* poses, int n, std::int64_t seq, std::int64_t utime_us,
                std::int32_t period_us, hrik_lcm::tcp_path_t& msg);

}  // namespace hrik::rt
