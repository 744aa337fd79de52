#include "solver/io/output.hpp"

#include <algorithm>
#include <sstream>

namespace fsidoe::io {

std::string history_csv(const std::vector<HistoryRow>& rows) {
  std::ostringstream out;
  out.precision(17);
  out << "t,C_T,C_L,tip_deflection,bending_deg,twist_deg,n_fsi\n";
  for (const auto& r : rows)
    out << r.t << ',' << r.C_T << ',' << r.C_L << ',' << r.tip_deflection << ',' << r.bending_deg << ','
        << r.twist_deg << ',' << r.n_fsi << '\n';
  return out.str();
}

ProgressReporter::ProgressReporter(std::ostream& out, int steps, int lines)
    : out_(out), steps_(steps), every_(std::max(1, (steps + lines - 1) / lines)) {}

void ProgressReporter::report(double t, int step, int n_fsi, double residual) {
  if (step % every_ != 0 && step != steps_) return;
  const nlohmann::json line = {
      {"t", t}, {"step", step}, {"steps", steps_}, {"n_fsi", n_fsi}, {"residual", residual}};
  out_ << line.dump() << '\n' << std::flush;
}

}  // namespace fsidoe::io
