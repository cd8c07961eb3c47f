#pragma once
// What the experiment writes: one CSV row per solve, and per solver x eps
// cell the error rate and the median and p99 solve time (markdown).
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace hrik::experiment {

struct Run {
  std::string solver;
  int n = -1;           // -1: not varied (the solver's configuration)
  double eps_deg = 0;   // kNoGuess: random guess
  int target = 0;
  bool valid = false;
  double time_us = 0;
  double position_error = 0, rotation_error = 0;  // inf when the joints are not finite
  double limit_violation = 0;
  int iterations = -1, restarts = -1;
  double max_motion = 0;  // largest |q - q_init| over the active joints, radians (c3's measure)
};

class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::string& model);
  ~CsvWriter();
  bool ok() const { return file_ != nullptr; }
  void write(const Run& r);
  void close();  // flushes: the plot script reads the file while this process still runs

 private:
  std::FILE* file_;
  std::string model_;
};

// Per (solver, n, eps): how many runs, how many valid, every time.
struct Cell {
  int runs = 0, valid = 0;
  std::vector<double> time_us;
  double errorRate() const { return runs ? 100.0 * (runs - valid) / runs : 0.0; }
};
using CellKey = std::tuple<std::string, int, double>;  // solver, n, eps
using Cells = std::map<CellKey, Cell>;

void addRun(Cells& cells, const Run& r);

// "subchains n=20", "subchains-iterative", "nonlinear", ...
std::string caseLabel(const std::string& solver, int n);

// The summary table (one row per (solver, n) in rows' order; per eps: error
// rate %, median and p99 us), and per eps the best of ours next to KDL.
std::string summaryMarkdown(const std::string& model, int targets, const Cells& cells,
                            const std::vector<std::pair<std::string, int>>& rows,
                            const std::vector<double>& eps_order);

}  // namespace hrik::experiment
