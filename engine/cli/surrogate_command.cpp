#include "engine/cli/surrogate_command.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/results/csv.hpp"
#include "surrogates/ensemble.hpp"

namespace fsidoe::cli {

namespace {

namespace fs = fsidoe::surrogates;

struct FitArgs {
  std::string data;
  std::vector<std::string> inputs;
  std::string output;
  std::vector<std::string> log;
  std::vector<std::string> members = fs::all_member_names();
  std::size_t best = 0;
  std::string predict;
  bool json = false;
};

// Blanks around a name or a number are no part of it ("St, h_s_star" on the command line or in a header).
std::string trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The named columns of a CSV file (RFC 4180, engine/results/csv.hpp) with a header row, as a matrix (one
// row per record); columns in `log` are replaced by their log10. Every error names the file, and the line
// and column where it has one.
Eigen::MatrixXd read_columns(const std::string& path, const std::vector<std::string>& names,
                             const std::vector<std::string>& log) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream content;
  content << in.rdbuf();
  std::vector<results::CsvRecord> records;
  try {
    records = results::parse_csv(content.str());
  } catch (const results::CsvError& e) {
    throw std::runtime_error(path + ":" + e.what());
  }
  if (records.empty()) throw std::runtime_error(path + ": empty file (expected a header line)");
  std::vector<std::string> header;
  for (const std::string& name : records.front().fields) header.push_back(trim(name));
  std::vector<std::size_t> index;
  for (const std::string& name : names) {
    std::size_t k = 0;
    while (k < header.size() && header[k] != name) ++k;
    if (k == header.size())
      throw std::runtime_error(path + ": no column \"" + name + "\" (columns: " + join(header) + ")");
    index.push_back(k);
  }
  std::vector<double> values;
  Eigen::Index rows = 0;
  for (std::size_t r = 1; r < records.size(); ++r) {
    const std::vector<std::string>& fields = records[r].fields;
    const std::string where = path + ":" + std::to_string(records[r].line);
    if (fields.size() != header.size())
      throw std::runtime_error(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                               std::to_string(header.size()));
    for (std::size_t c = 0; c < names.size(); ++c) {
      const std::string text = trim(fields[index[c]]);
      const std::string column = where + ": column \"" + names[c] + "\"";
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0')
        throw std::runtime_error(column + ": \"" + text + "\" is not a number");
      if (!std::isfinite(v)) throw std::runtime_error(column + ": " + text + " is not a finite number");
      const bool take_log = std::find(log.begin(), log.end(), names[c]) != log.end();
      if (take_log && !(v > 0.0))
        throw std::runtime_error(column + ": --log needs positive values, got " + text);
      values.push_back(take_log ? std::log10(v) : v);
    }
    ++rows;
  }
  if (rows == 0) throw std::runtime_error(path + ": no data rows");
  const auto cols = static_cast<Eigen::Index>(names.size());
  return Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values.data(),
                                                                                            rows, cols);
}

void print_text(const FitArgs& a, const fs::Ensemble& e, Eigen::Index n, Eigen::Index press_max_points,
                const Eigen::MatrixXd& points, const fs::EnsemblePrediction* p) {
  std::cout << "fitted " << e.size() << " members and their PRESS-weighted average on " << n << " points of "
            << a.data << " (inputs " << join(a.inputs) << "; output " << a.output << ")\n";
  std::cout << std::left << std::setw(8) << "member" << std::right << std::setw(14) << "RMS PRESS*"
            << std::setw(10) << "weight"
            << "\n";
  for (std::size_t i = 0; i < e.size(); ++i)
    std::cout << std::left << std::setw(8) << e.member(i).name() << std::right << std::setw(14)
              << std::setprecision(4) << e.press()[static_cast<Eigen::Index>(i)] << std::setw(10)
              << std::fixed << e.weights()[static_cast<Eigen::Index>(i)] << std::defaultfloat << "\n";
  if (e.ensemble_press())
    std::cout << "ensemble RMS PRESS* " << std::setprecision(4) << *e.ensemble_press()
              << " (leave-one-out of the whole fit)\n";
  else
    std::cout << "ensemble RMS PRESS* not computed (more than " << press_max_points << " points)\n";
  std::cout << "* on the standardized output (divided by its standard deviation)\n";
  if (p == nullptr) return;
  std::cout << "\npredictions for " << a.predict << "\n";
  for (const std::string& name : a.inputs) std::cout << std::setw(12) << name;
  std::cout << std::setw(12) << "mean" << std::setw(12) << "uncertainty";
  for (const std::string& name : e.names()) std::cout << std::setw(12) << name;
  std::cout << "\n" << std::setprecision(6);
  for (Eigen::Index r = 0; r < points.rows(); ++r) {
    for (std::size_t k = 0; k < a.inputs.size(); ++k) {
      const double v = points(r, static_cast<Eigen::Index>(k));
      const bool logged = std::find(a.log.begin(), a.log.end(), a.inputs[k]) != a.log.end();
      std::cout << std::setw(12) << (logged ? std::pow(10.0, v) : v);
    }
    std::cout << std::setw(12) << p->mean[r] << std::setw(12) << p->uncertainty[r];
    for (Eigen::Index m = 0; m < p->members.cols(); ++m) std::cout << std::setw(12) << p->members(r, m);
    std::cout << "\n";
  }
}

void print_json(const fs::Ensemble& e, const fs::EnsemblePrediction* p) {
  nlohmann::json members = nlohmann::json::array();
  for (std::size_t i = 0; i < e.size(); ++i)
    members.push_back({{"name", e.member(i).name()},
                       {"press", e.press()[static_cast<Eigen::Index>(i)]},
                       {"weight", e.weights()[static_cast<Eigen::Index>(i)]}});
  nlohmann::json predictions = nlohmann::json::array();
  if (p != nullptr)
    for (Eigen::Index r = 0; r < p->mean.size(); ++r) {
      nlohmann::json by_member = nlohmann::json::object();
      for (std::size_t i = 0; i < e.size(); ++i)
        by_member[e.member(i).name()] = p->members(r, static_cast<Eigen::Index>(i));
      predictions.push_back(
          {{"mean", p->mean[r]}, {"uncertainty", p->uncertainty[r]}, {"members", by_member}});
    }
  const nlohmann::json out = {
      {"members", members},
      {"ensemble_press", e.ensemble_press() ? nlohmann::json(*e.ensemble_press()) : nullptr},
      {"predictions", predictions}};
  std::cout << out.dump(2) << "\n";
}

std::vector<std::string> trimmed(std::vector<std::string> names) {
  for (std::string& n : names) n = trim(n);
  return names;
}

void run_fit(FitArgs a) {
  // "a, b" on the command line names the columns a and b.
  a.inputs = trimmed(a.inputs);
  a.log = trimmed(a.log);
  a.members = trimmed(a.members);
  a.output = trim(a.output);
  for (const std::string& name : a.log)
    if (std::find(a.inputs.begin(), a.inputs.end(), name) == a.inputs.end())
      throw std::runtime_error("--log " + name + ": not one of the --inputs (" + join(a.inputs) + ")");
  const Eigen::MatrixXd X = read_columns(a.data, a.inputs, a.log);
  const Eigen::VectorXd y = read_columns(a.data, {a.output}, {}).col(0);
  for (Eigen::Index k = 0; k < X.cols(); ++k)
    if ((X.col(k).array() == X(0, k)).all())
      throw std::runtime_error(a.data + ": column \"" + a.inputs[static_cast<std::size_t>(k)] +
                               "\" is constant; drop it from --inputs");
  Eigen::MatrixXd points;
  if (!a.predict.empty()) points = read_columns(a.predict, a.inputs, a.log);

  fs::EnsembleOptions options;
  options.members = a.members;
  options.best = a.best;
  fs::Ensemble e;
  try {
    e = fs::Ensemble::fit(X, y, fs::UnitBox::bounding(X), options);
  } catch (const std::invalid_argument& err) {
    throw std::runtime_error(a.data + ": " + err.what());
  }
  fs::EnsemblePrediction prediction;
  if (!a.predict.empty()) prediction = e.predict(points);
  const fs::EnsemblePrediction* p = a.predict.empty() ? nullptr : &prediction;
  if (a.json)
    print_json(e, p);
  else
    print_text(a, e, X.rows(), options.ensemble_press_max_points, points, p);
}

}  // namespace

void add_surrogate_command(CLI::App& app) {
  CLI::App* surrogate = app.add_subcommand("surrogate", "Fit surrogate models on a table of results");
  surrogate->require_subcommand(1);
  CLI::App* fit = surrogate->add_subcommand(
      "fit",
      "Fit PRS, KRG, SVR1-SVR6 and their PRESS-weighted average (WAS); print PRESS, weights, predictions");
  auto args = std::make_shared<FitArgs>();
  fit->add_option("data", args->data, "CSV table with a header row (DATA.csv)")->required();
  fit->add_option("--inputs", args->inputs, "input columns, comma-separated")->required()->delimiter(',');
  fit->add_option("--output", args->output, "output column")->required();
  fit->add_option("--log", args->log, "inputs fitted in log10 scale, comma-separated")->delimiter(',');
  fit->add_option("--members", args->members, "members to fit (default: PRS,KRG,SVR1,...,SVR6)")
      ->delimiter(',');
  fit->add_option("--best", args->best, "weight only the k members with the least PRESS (default: all)");
  fit->add_option("--predict", args->predict, "CSV table of points (the input columns) to predict");
  fit->add_flag("--json", args->json, "print JSON instead of tables");
  fit->callback([args] {
    try {
      run_fit(*args);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      throw CLI::RuntimeError(2);
    }
  });
}

}  // namespace fsidoe::cli
