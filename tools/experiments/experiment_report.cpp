#include "experiment_report.h"

#include <algorithm>
#include <cmath>

#include "experiment_options.h"

namespace hrik::experiment {

namespace {

double quantile(std::vector<double> v, double f) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(f * (v.size() - 1) + 0.5))];
}

// Microseconds with the digits that matter: 0.85, 28.3, 3830.
std::string us(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, v < 10 ? "%.2f" : v < 100 ? "%.1f" : "%.0f", v);
  return buf;
}

std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

bool isKdl(const std::string& solver) { return solver.rfind("KDL", 0) == 0; }
// The parametrisation searches are a study (no criteria), not a variant.
bool isVariant(const std::string& solver) { return !isKdl(solver) && solver.rfind("search", 0) != 0; }

}  // namespace

CsvWriter::CsvWriter(const std::string& path, const std::string& model)
    : file_(std::fopen(path.c_str(), "w")), model_(model) {
  if (file_)
    std::fputs("model,solver,n,eps_deg,target,valid,time_us,position_error,rotation_error,limit_violation,"
               "iterations,restarts,max_motion_rad\n", file_);
}

CsvWriter::~CsvWriter() { close(); }

void CsvWriter::close() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

void CsvWriter::write(const Run& r) {
  // Empty fields: not varied (n) or not reported by the solver.
  char n[16] = "", it[16] = "", rs[16] = "";
  if (r.n >= 0) std::snprintf(n, sizeof n, "%d", r.n);
  if (r.iterations >= 0) std::snprintf(it, sizeof it, "%d", r.iterations);
  if (r.restarts >= 0) std::snprintf(rs, sizeof rs, "%d", r.restarts);
  std::fprintf(file_, "%s,%s,%s,%s,%d,%d,%.3f,%.3e,%.3e,%.3e,%s,%s,%.4f\n", model_.c_str(), r.solver.c_str(), n,
               epsLabel(r.eps_deg).c_str(), r.target, r.valid ? 1 : 0, r.time_us, r.position_error,
               r.rotation_error, r.limit_violation, it, rs, r.max_motion);
}

void addRun(Cells& cells, const Run& r) {
  Cell& c = cells[CellKey{r.solver, r.n, r.eps_deg}];
  ++c.runs;
  c.valid += r.valid;
  c.time_us.push_back(r.time_us);
}

std::string caseLabel(const std::string& solver, int n) {
  if (n < 0) return solver;
  if (solver.rfind("search", 0) == 0) return solver + ", " + std::to_string(n) + " samples";
  return solver + " n=" + std::to_string(n);
}

std::string summaryMarkdown(const std::string& model, int targets, const Cells& cells,
                            const std::vector<std::pair<std::string, int>>& rows,
                            const std::vector<double>& eps_order) {
  std::string s = "# Experiment summary: " + model + "\n\n";
  s += std::to_string(targets) + " reachable targets per eps (\"runs per eps\": KDL may run on fewer, --kdl-targets); error = checkValidity fails "
       "(TCP beyond 1e-6 m / 1e-6 rad, a joint beyond its limits, passive joint off its coupling). "
       "Cells: error rate %, median / p99 solve time in microseconds.\n\n";
  s += "| solver | runs per eps |";
  for (double e : eps_order) s += " eps " + epsLabel(e) + " |";
  s += "\n|---|---:|";
  for (size_t i = 0; i < eps_order.size(); ++i) s += "---:|";
  s += "\n";
  for (const auto& [solver, n] : rows) {
    int runs = 0;
    std::string line;
    for (double e : eps_order) {
      const auto it = cells.find(CellKey{solver, n, e});
      if (it == cells.end()) {
        line += " - |";
        continue;
      }
      runs = std::max(runs, it->second.runs);
      line += format(" %.1f %%", it->second.errorRate()) + " (" + us(quantile(it->second.time_us, 0.5)) + " / " +
              us(quantile(it->second.time_us, 0.99)) + ") |";
    }
    s += "| " + caseLabel(solver, n) + " | " + std::to_string(runs) + " |" + line + "\n";
  }

  // Per eps: our variant with the lowest error rate (ties: faster median), and KDL.
  s += "\n## Best of our variants per eps, and KDL\n\n| eps | best of ours | error rate | median (us) | p99 (us) |"
       " KDL | KDL error rate | KDL median (us) |\n|---|---|---:|---:|---:|---|---:|---:|\n";
  for (double e : eps_order) {
    const Cell* best = nullptr;
    std::string best_label;
    const Cell* kdl = nullptr;
    std::string kdl_label;
    for (const auto& [key, cell] : cells) {
      if (std::get<2>(key) != e) continue;
      if (isKdl(std::get<0>(key))) kdl = &cell, kdl_label = std::get<0>(key);
      if (!isVariant(std::get<0>(key))) continue;
      const bool better = !best || cell.errorRate() < best->errorRate() ||
                          (cell.errorRate() == best->errorRate() &&
                           quantile(cell.time_us, 0.5) < quantile(best->time_us, 0.5));
      if (better) best = &cell, best_label = caseLabel(std::get<0>(key), std::get<1>(key));
    }
    if (!best) continue;
    s += "| " + epsLabel(e) + " | " + best_label + format(" | %.2f %% | ", best->errorRate()) +
         us(quantile(best->time_us, 0.5)) + " | " + us(quantile(best->time_us, 0.99));
    if (kdl)
      s += " | " + kdl_label + format(" (%.0f runs) | %.1f %% | ", kdl->runs, kdl->errorRate()) +
           us(quantile(kdl->time_us, 0.5)) + " |";
    else
      s += " | - | - | - |";
    s += "\n";
  }
  return s;
}

}  // namespace hrik::experiment
