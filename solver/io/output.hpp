// What fsi-solve writes: files replaced atomically (solver/io/atomic_file.hpp), the history table, throttled
// progress lines.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "solver/io/atomic_file.hpp"

namespace fsidoe::io {

// One row of history.csv.
struct HistoryRow {
  double t = 0, C_T = 0, C_L = 0, tip_deflection = 0, bending_deg = 0, twist_deg = 0;
  int n_fsi = 0;
};

// "t,C_T,C_L,tip_deflection,bending_deg,twist_deg,n_fsi" and one line per row (17 significant digits).
std::string history_csv(const std::vector<HistoryRow>& rows);

// One JSON object per line on `out`, about `lines` of them per run plus the last step's.
class ProgressReporter {
 public:
  ProgressReporter(std::ostream& out, int steps, int lines = 100);
  void report(double t, int step, int n_fsi, double residual);

 private:
  std::ostream& out_;
  int steps_, every_;
};

}  // namespace fsidoe::io
