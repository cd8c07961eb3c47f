#pragma once
// The options the tracking benchmarks share: --model FILE, repeatable (every
// model given, in order), and --kinds LIST (path kinds, tracking_paths.h;
// the list replaces the tool's default).
#include <string>
#include <vector>

#include "hrik/workloads/tracking_paths.h"
#include "options.h"

namespace hrik::tools {

inline void addModelsOption(Options& cli, std::vector<std::string>* models) {
  cli.custom("--model", [models](const std::string& v, std::string*) {
    models->push_back(v);
    return true;
  });
}

inline void addKindsOption(Options& cli, std::vector<workloads::PathKind>* kinds) {
  cli.custom("--kinds", [kinds](const std::string& v, std::string* error) {
    std::string why;
    return workloads::pathKindsFromList(v, kinds, &why) || (*error = "a list of path kinds (" + why + ")", false);
  });
}

}  // namespace hrik::tools
