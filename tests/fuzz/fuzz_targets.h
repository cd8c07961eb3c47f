#pragma once
// The fuzz targets: every parser of outside input, each as a plain function
// that must return 0 for any bytes, and abort (a finding) when a result
// breaks what its parser promises. libFuzzer drives them in the clang build
// (fuzz_main.cpp, tools/fuzz.sh); the replay test runs the seed corpus and
// every input that ever crashed one of them in the normal builds.
#include <cstddef>
#include <cstdint>

namespace hrik::fuzz {

// tcp_targets_t packets through our decoder and TargetGate::admit (Justin).
int tcpTargets(const std::uint8_t* data, std::size_t size);
// tcp_path_t packets through our decoder and PathGate::admit (Justin).
int tcpPath(const std::uint8_t* data, std::size_t size);
// joint_state_t packets through our decoder and admitJointState (Justin).
int jointState(const std::uint8_t* data, std::size_t size);
// hrik_batch target lines (and so the tools' pose-line parser), Justin and lwr.
int batchLine(const std::uint8_t* data, std::size_t size);
// A URDF loaded with Justin's sidecar.
int urdf(const std::uint8_t* data, std::size_t size);
// A sidecar loaded next to Justin's URDF.
int sidecar(const std::uint8_t* data, std::size_t size);
// A solver configuration, loaded and applied to Justin.
int solverConfig(const std::uint8_t* data, std::size_t size);

struct Target {
  const char* name;  // also the corpus directory's
  int (*run)(const std::uint8_t*, std::size_t);
};
inline constexpr Target kTargets[] = {{"tcp_targets", tcpTargets}, {"tcp_path", tcpPath},
                                      {"joint_state", jointState},
                                      {"batch_line", batchLine},   {"urdf", urdf},
                                      {"sidecar", sidecar},         {"solver_config", solverConfig}};

}  // namespace hrik::fuzz
