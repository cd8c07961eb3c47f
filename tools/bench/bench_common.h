#pragma once
// What the benchmark tools share: their command line, loading the model.
// (Their workloads: hrik/workloads/.)
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "hrik/model/kinematics.h"
#include "hrik/loader/model_loader.h"
#include "options.h"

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
  const std::string count_option = "--" + count_flag;
  const std::string usage = std::string("usage: ") + argv[0] + " [--model FILE.yaml] [" + count_option +
                            " N] [--quick] [--markdown FILE]\n";
  tools::Options p(argv[0], usage);
  bool quick = false;
  p.text("--model", &a.model_path);
  p.integer(count_option.c_str(), &a.count, 10, 100000000);
  p.flag("--quick", &quick);
  p.text("--markdown", &a.markdown);
  p.parse(argc, argv);
  if (quick) a.count = quick_count;
  return a;
}

// The model, or a message naming file and element and exit code 2.
inline std::unique_ptr<Model> loadOrExit(const std::string& path) {
  LoadError err;
  auto m = loadModel(path, &err);
  if (!m) {
    std::fprintf(stderr, "error: %s\n", err.what().c_str());
    std::exit(2);
  }
  return m;
}

}  // namespace hrik::bench
