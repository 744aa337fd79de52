#include "solver/io/output.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fsidoe::io {

void write_atomically(const std::string& path, const std::string& content) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + temporary);
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary);
    throw std::runtime_error("cannot rename " + temporary + " to " + path + ": " + error.message());
  }
}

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
