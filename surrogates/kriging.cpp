#include "surrogates/kriging.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "surrogates/batch_kernels.hpp"
#include "surrogates/json_eigen.hpp"
#include "surrogates/kriging_detail.hpp"

namespace fsidoe::surrogates {

namespace {

// Below this reciprocal condition number a nugget keeps the solves at ~4 of 16 digits. On Branin's 30
// points the closed-form leave-one-out at condition 7e12 still agrees with 45-digit arithmetic to 5 digits,
// and the smooth optimum lies there: 1e-10 (condition 1e10) tripled the leave-one-out error.
constexpr double kMinRcond = 1e-12;
// The variance works on blocks of points so that the block-by-training-points matrices stay in cache.
constexpr Eigen::Index kBlock = 256;

Eigen::MatrixXd correlation(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::VectorXd& theta) {
  return detail::kernel_block({KernelType::gaussian, theta}, A, B);
}

Eigen::MatrixXd trend_basis(const Eigen::MatrixXd& U) {
  Eigen::MatrixXd F(U.rows(), U.cols() + 1);
  F << Eigen::VectorXd::Ones(U.rows()), U;
  return F;
}

// Factors R + lambda I and returns lambda: the fixed one, else 0 or the smallest reliable one.
double factor_correlation(const Eigen::MatrixXd& R, std::optional<double> fixed,
                          Eigen::LLT<Eigen::MatrixXd>& llt) {
  const Eigen::Index n = R.rows();
  if (fixed) {
    llt.compute(R + *fixed * Eigen::MatrixXd::Identity(n, n));
    if (llt.info() != Eigen::Success) {
      std::ostringstream s;
      s << "KRG: the correlation matrix with the fixed nugget " << *fixed << " is not positive definite";
      throw std::runtime_error(s.str());
    }
    return *fixed;
  }
  llt.compute(R);
  const double rcond = llt.info() == Eigen::Success ? llt.rcond() : 0.0;
  if (rcond >= kMinRcond) return 0.0;
  const double norm1 = R.cwiseAbs().colwise().sum().maxCoeff();
  for (double nugget = norm1 * (kMinRcond - rcond); nugget < 1.0; nugget *= 10.0) {
    llt.compute(R + nugget * Eigen::MatrixXd::Identity(n, n));
    // rcond is an estimate: a factor of 10 below the target is still the intended conditioning.
    if (llt.info() == Eigen::Success && llt.rcond() >= 0.1 * kMinRcond) return nugget;
  }
  throw std::runtime_error("KRG: the correlation matrix cannot be factored even with a nugget of 1");
}

// The generalized-least-squares kriging system at fixed theta.
struct System {
  Eigen::LLT<Eigen::MatrixXd> correlation_llt;
  Eigen::LLT<Eigen::MatrixXd> trend_llt;
  Eigen::MatrixXd F;
  double nugget = 0.0;
  Eigen::VectorXd beta;
  Eigen::VectorXd weights;
  double sigma2 = 0.0;
};

void factor_trend(System& s) {
  const Eigen::MatrixXd G = s.F.transpose() * s.correlation_llt.solve(s.F);
  s.trend_llt.compute(G);
  if (s.trend_llt.info() != Eigen::Success || s.trend_llt.rcond() < 1e-12)
    throw std::invalid_argument(
        "KRG: the points do not determine a linear trend (they lie in a lower-dimensional plane)");
}

// The number of degrees of freedom sigma^2 is estimated with.
double variance_dof(Eigen::Index n, Eigen::Index d, KrigingLikelihood likelihood) {
  return static_cast<double>(likelihood == KrigingLikelihood::restricted ? n - d - 1 : n);
}

System solve_system(const Eigen::MatrixXd& U, const Eigen::VectorXd& z, const Eigen::VectorXd& theta,
                    std::optional<double> nugget, KrigingLikelihood likelihood) {
  System s;
  s.nugget = factor_correlation(correlation(U, U, theta), nugget, s.correlation_llt);
  s.F = trend_basis(U);
  factor_trend(s);
  s.beta = s.trend_llt.solve(s.F.transpose() * s.correlation_llt.solve(z));
  const Eigen::VectorXd residual = z - s.F * s.beta;
  s.weights = s.correlation_llt.solve(residual);
  s.sigma2 = residual.dot(s.weights) / variance_dof(U.rows(), U.cols(), likelihood);
  return s;
}

Eigen::MatrixXd without_row(const Eigen::MatrixXd& M, Eigen::Index i) {
  Eigen::MatrixXd out(M.rows() - 1, M.cols());
  out << M.topRows(i), M.bottomRows(M.rows() - 1 - i);
  return out;
}

Eigen::VectorXd without_entry(const Eigen::VectorXd& v, Eigen::Index i) {
  Eigen::VectorXd out(v.size() - 1);
  out << v.head(i), v.tail(v.size() - 1 - i);
  return out;
}

void check_options(const KrigingOptions& o, Eigen::Index d) {
  if (!(o.log10_theta_lower < o.log10_theta_upper))
    throw std::invalid_argument("KRG: log10_theta_lower must be below log10_theta_upper");
  if (o.starts < 1) throw std::invalid_argument("KRG: starts must be at least 1");
  if (o.nugget && !(*o.nugget >= 0.0 && std::isfinite(*o.nugget)))
    throw std::invalid_argument("KRG: the nugget must be finite and >= 0");
  if (o.theta) {
    if (o.theta->size() != d)
      throw std::invalid_argument("KRG: " + std::to_string(o.theta->size()) + " fixed theta values for " +
                                  std::to_string(d) + " inputs");
    if (!(o.theta->array() > 0.0).all() || !o.theta->allFinite())
      throw std::invalid_argument("KRG: every fixed theta must be positive and finite");
  }
}

}  // namespace

double Kriging::negative_log_likelihood(const Eigen::MatrixXd& U, const Eigen::VectorXd& z,
                                        const Eigen::VectorXd& theta, std::optional<double> nugget,
                                        KrigingLikelihood likelihood) {
  const System s = solve_system(U, z, theta, nugget, likelihood);
  double log_det = 2.0 * s.correlation_llt.matrixLLT().diagonal().array().log().sum();
  if (likelihood == KrigingLikelihood::restricted)
    log_det += 2.0 * s.trend_llt.matrixLLT().diagonal().array().log().sum();
  // An output exactly on the trend has sigma^2 = 0; clamping keeps the objective finite for the optimizer.
  const double sigma2 = std::max(s.sigma2, std::numeric_limits<double>::min());
  return variance_dof(U.rows(), U.cols(), likelihood) * std::log(sigma2) + log_det;
}

void Kriging::check_num_points(Eigen::Index n, Eigen::Index d) const {
  if (n < d + 2)
    throw std::invalid_argument("KRG: a linear trend in " + std::to_string(d) + " inputs needs at least " +
                                std::to_string(d + 2) + " points (one more for leave-one-out), got " +
                                std::to_string(n));
}

Eigen::VectorXd Kriging::fit_standardized(const Eigen::MatrixXd& U, const Eigen::VectorXd& z) {
  check_options(options_, U.cols());
  const Eigen::VectorXd theta =
      options_.theta ? *options_.theta : detail::maximize_kriging_likelihood(U, z, options_);
  System s = solve_system(U, z, theta, options_.nugget, options_.likelihood);
  const Eigen::Index n = U.rows();

  Eigen::VectorXd loo(n);
  if (options_.loo == LooMethod::closed_form) {
    // Dubrule 1983: e_i = [A z]_i / A_ii with A = K^-1 - K^-1 F G^-1 F^T K^-1 the upper-left block of
    // the inverse bordered matrix [[K, F], [F^T, 0]]^-1; A z is the weights vector.
    const Eigen::MatrixXd K_inv = s.correlation_llt.solve(Eigen::MatrixXd::Identity(n, n));
    const Eigen::MatrixXd V = s.trend_llt.matrixL().solve((K_inv * s.F).transpose());
    const Eigen::VectorXd a_diag = K_inv.diagonal() - V.colwise().squaredNorm().transpose();
    loo = s.weights.cwiseQuotient(a_diag);
  } else {
    // Refit at the same theta and nugget: the n - 1 point system is the submatrix of this one.
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::MatrixXd Ui = without_row(U, i);
      const System si = solve_system(Ui, without_entry(z, i), theta, s.nugget, options_.likelihood);
      const double prediction =
          trend_basis(U.row(i)).row(0).dot(si.beta) + correlation(U.row(i), Ui, theta).row(0).dot(si.weights);
      loo[i] = z[i] - prediction;
    }
  }

  points_ = U;
  theta_ = theta;
  nugget_ = s.nugget;
  sigma2_ = s.sigma2;
  beta_ = std::move(s.beta);
  weights_ = std::move(s.weights);
  correlation_llt_ = std::move(s.correlation_llt);
  trend_llt_ = std::move(s.trend_llt);
  return loo;
}

Eigen::MatrixXd Kriging::cross_correlation(const Eigen::MatrixXd& U) const {
  return correlation(U, points_, theta_);
}

Eigen::VectorXd Kriging::predict_standardized(const Eigen::MatrixXd& U) const {
  const Eigen::VectorXd trend = (U * beta_.tail(U.cols())).array() + beta_[0];
  return trend + detail::kernel_sum({KernelType::gaussian, theta_}, U, points_, weights_);
}

Eigen::VectorXd Kriging::variance_standardized(const Eigen::MatrixXd& U) const {
  Eigen::VectorXd out(U.rows());
  const Eigen::MatrixXd F = trend_basis(points_);
  for (Eigen::Index b = 0; b < U.rows(); b += kBlock) {
    const Eigen::Index m = std::min(kBlock, U.rows() - b);
    const Eigen::MatrixXd Ub = U.middleRows(b, m);
    const Eigen::MatrixXd Rt = cross_correlation(Ub).transpose();  // n x m
    const Eigen::MatrixXd W = correlation_llt_.solve(Rt);
    const Eigen::MatrixXd u = F.transpose() * W - trend_basis(Ub).transpose();
    const Eigen::VectorXd mse = (1.0 - Rt.cwiseProduct(W).colwise().sum().array() +
                                 trend_llt_.matrixL().solve(u).colwise().squaredNorm().array())
                                    .transpose();
    // Rounding can push the mean squared error slightly below 0 at the training points.
    out.segment(b, m) = (sigma2_ * mse.array()).max(0.0).matrix();
  }
  return out;
}

void Kriging::factor() {
  System s;
  s.nugget = factor_correlation(correlation(points_, points_, theta_), nugget_, s.correlation_llt);
  s.F = trend_basis(points_);
  factor_trend(s);
  correlation_llt_ = std::move(s.correlation_llt);
  trend_llt_ = std::move(s.trend_llt);
}

nlohmann::json Kriging::model_to_json() const {
  return {{"points", detail::matrix_to_json(points_)},
          {"theta", detail::vector_to_json(theta_)},
          {"nugget", nugget_},
          {"sigma2", sigma2_},
          {"beta", detail::vector_to_json(beta_)},
          {"weights", detail::vector_to_json(weights_)}};
}

void Kriging::model_from_json(const nlohmann::json& j, Eigen::Index dim) {
  if (!j.is_object()) throw std::invalid_argument("KRG JSON: expected an object");
  for (const char* key : {"points", "theta", "nugget", "sigma2", "beta", "weights"})
    if (!j.contains(key)) throw std::invalid_argument(std::string("KRG JSON: missing \"") + key + "\"");
  points_ = detail::matrix_from_json(j.at("points"), dim, "KRG JSON points");
  theta_ = detail::vector_from_json(j.at("theta"), "KRG JSON theta");
  beta_ = detail::vector_from_json(j.at("beta"), "KRG JSON beta");
  weights_ = detail::vector_from_json(j.at("weights"), "KRG JSON weights");
  nugget_ = j.at("nugget").get<double>();
  sigma2_ = j.at("sigma2").get<double>();
  if (theta_.size() != dim || beta_.size() != dim + 1 || weights_.size() != points_.rows())
    throw std::invalid_argument("KRG JSON: theta, beta and weights do not match the points and inputs");
  factor();
}

}  // namespace fsidoe::surrogates
