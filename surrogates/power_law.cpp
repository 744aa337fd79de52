#include "surrogates/power_law.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fsidoe::surrogates {

double PowerLaw::operator()(double x) const { return coefficient * std::pow(x, exponent); }

nlohmann::json PowerLaw::to_json() const {
  return {{"coefficient", coefficient},
          {"exponent", exponent},
          {"r_squared", r_squared},
          {"points", points},
          {"skipped", skipped}};
}

PowerLaw PowerLaw::from_json(const nlohmann::json& j) {
  for (const char* key : {"coefficient", "exponent", "r_squared", "points", "skipped"})
    if (!j.is_object() || !j.contains(key))
      throw std::invalid_argument(std::string("power law JSON: missing \"") + key + "\"");
  PowerLaw p;
  p.coefficient = j.at("coefficient").get<double>();
  p.exponent = j.at("exponent").get<double>();
  p.r_squared = j.at("r_squared").get<double>();
  p.points = j.at("points").get<Eigen::Index>();
  p.skipped = j.at("skipped").get<Eigen::Index>();
  return p;
}

PowerLaw fit_power_law(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  if (x.size() != y.size())
    throw std::invalid_argument("power-law fit: " + std::to_string(x.size()) + " x values but " +
                                std::to_string(y.size()) + " y values");
  Eigen::VectorXd lx(x.size()), ly(x.size());
  Eigen::Index m = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (x[i] > 0.0 && y[i] > 0.0 && std::isfinite(x[i]) && std::isfinite(y[i])) {
      lx[m] = std::log10(x[i]);
      ly[m++] = std::log10(y[i]);
    }
  PowerLaw p;
  p.points = m;
  p.skipped = x.size() - m;
  if (m < 2)
    throw std::invalid_argument("power-law fit: " + std::to_string(m) + " pairs with positive x and y (" +
                                std::to_string(p.skipped) + " skipped); at least 2 are needed");
  lx.conservativeResize(m);
  ly.conservativeResize(m);
  // Centred sums: the closed-form simple regression without cancellation.
  const double mx = lx.mean(), my = ly.mean();
  const Eigen::ArrayXd dx = lx.array() - mx, dy = ly.array() - my;
  const double sxx = dx.square().sum();
  if (sxx == 0.0) {
    std::ostringstream s;
    s << "power-law fit: every x equals " << std::pow(10.0, mx) << "; the exponent is undetermined";
    throw std::invalid_argument(s.str());
  }
  p.exponent = (dx * dy).sum() / sxx;
  p.coefficient = std::pow(10.0, my - p.exponent * mx);
  const double ss_tot = dy.square().sum();
  const double ss_res = (dy - p.exponent * dx).square().sum();
  p.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 1.0;
  return p;
}

PowerLaw fit_thrust_law(const Eigen::VectorXd& gamma_thrust, const Eigen::VectorXd& thrust,
                        const Eigen::VectorXd& pi1, const Eigen::VectorXd& st) {
  if (thrust.size() != pi1.size() || thrust.size() != st.size())
    throw std::invalid_argument("thrust law: thrust, Pi1 and St must have the same size");
  return fit_power_law(gamma_thrust, thrust.cwiseQuotient(pi1.cwiseProduct(st)));
}

PowerLaw fit_coupling_law(const Eigen::VectorXd& gamma_fsi, const Eigen::VectorXd& n_fsi) {
  return fit_power_law(gamma_fsi, n_fsi);
}

}  // namespace fsidoe::surrogates
