#pragma once
// What the benchmark tools share: their command line, loading the model.
// (Their workloads: hrik/workloads/.)
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "hrik/model/kinematics.h"
#include "hrik/loader/model_loader.h"

namespace hrik::bench {

struct Args {
  std::string model_path;
  std::string markdown;  // also write the table here, if set
  int count;             // samples or targets
};

// [--model FILE.yaml] [--<count_flag> N] [--quick] [--markdown FILE]; exits 2 on a bad option.
inline Args parseArgs(int argc, char** argv, const std::string& default_model, const std::string& count_flag,
                      int default_count, int quick_count) {
  Args a{std::string(HRIK_MODEL_DIR) + "/" + default_model, "", default_count};
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--model" && i + 1 < argc) a.model_path = argv[++i];
    else if (s == "--" + count_flag && i + 1 < argc) a.count = std::max(10, std::atoi(argv[++i]));
    else if (s == "--quick") a.count = quick_count;
    else if (s == "--markdown" && i + 1 < argc) a.markdown = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--model FILE.yaml] [--%s N] [--quick] [--markdown FILE]\n", argv[0],
                   count_flag.c_str());
      std::exit(2);
    }
  }
  return a;
}

// The model, or a message naming file and element and exit code 1.
inline std::unique_ptr<Model> loadOrExit(const std::string& path) {
  LoadError err;
  auto m = loadModel(path, &err);
  if (!m) {
    std::fprintf(stderr, "error: %s\n", err.what().c_str());
    std::exit(1);
  }
  return m;
}

}  // namespace hrik::bench
