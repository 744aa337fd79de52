// KRG: universal kriging with a linear trend and a Gaussian correlation, one theta per input, theta by
// maximum likelihood (Sacks, Welch, Mitchell & Wynn 1989); leave-one-out in closed form (Dubrule 1983).
#pragma once

#include <Eigen/Cholesky>
#include <optional>

#include "surrogates/surrogate.hpp"

namespace fsidoe::surrogates {

struct KrigingOptions {
  /// Box for maximum likelihood over log10(theta_k), the same for every input (unit-cube coordinates).
  double log10_theta_lower = -2.0;
  double log10_theta_upper = 3.0;
  /// Local BOBYQA runs from a seeded Latin hypercube of starting points; the best one wins.
  int starts = 4;
  /// Fixed correlation parameters (one per input): skips maximum likelihood.
  std::optional<Eigen::VectorXd> theta;
  /// Fixed nugget: skips the automatic choice (0 forces exact interpolation or a factorization error).
  std::optional<double> nugget;
  LooMethod loo = LooMethod::closed_form;
};

/// z(u) = f(u)^T beta + r(u)^T (R + lambda I)^{-1} (z - F beta) with f(u) = [1, u], correlation
/// R_ij = exp(-sum_k theta_k (u_ik - u_jk)^2) and generalized-least-squares beta. The nugget lambda is 0
/// unless R + 0 I is too ill-conditioned to factor reliably (reciprocal condition number below 1e-10);
/// it then grows from |R|_1 * 1e-10 by factors of 10 until the factorization is reliable. Needs at least
/// d + 2 points (the trend has d + 1 terms, leave-one-out removes one more).
class Kriging final : public Surrogate {
 public:
  explicit Kriging(KrigingOptions options = {}) : options_(std::move(options)) {}

  std::string name() const override { return "KRG"; }
  std::unique_ptr<Surrogate> clone() const override { return std::make_unique<Kriging>(*this); }
  bool has_variance() const override { return true; }

  const Eigen::VectorXd& theta() const { return theta_; }
  double nugget() const { return nugget_; }
  /// Process variance sigma^2 on the standardized output.
  double process_variance() const { return sigma2_; }
  /// Trend coefficients [beta_0, beta_1 .. beta_d] on the standardized output.
  const Eigen::VectorXd& trend() const { return beta_; }

  /// The concentrated negative log-likelihood n log(sigma^2) + log det(R + lambda I) that fit() minimizes,
  /// at the given theta, for unit-cube inputs U and standardized outputs z.
  static double negative_log_likelihood(const Eigen::MatrixXd& U, const Eigen::VectorXd& z,
                                        const Eigen::VectorXd& theta, std::optional<double> nugget = {});

 private:
  Eigen::VectorXd fit_standardized(const Eigen::MatrixXd& U, const Eigen::VectorXd& z) override;
  Eigen::VectorXd predict_standardized(const Eigen::MatrixXd& U) const override;
  Eigen::VectorXd variance_standardized(const Eigen::MatrixXd& U) const override;
  void check_num_points(Eigen::Index n, Eigen::Index d) const override;
  nlohmann::json model_to_json() const override;
  void model_from_json(const nlohmann::json& j, Eigen::Index dim) override;

  // Correlations between the rows of U and the training points, one row per point of U.
  Eigen::MatrixXd cross_correlation(const Eigen::MatrixXd& U) const;
  // Factorizations for the variance, rebuilt from the stored model (deterministic, so bit-identical).
  void factor();

  KrigingOptions options_;
  Eigen::MatrixXd points_;  // training inputs in the unit cube
  Eigen::VectorXd theta_;
  double nugget_ = 0.0;
  double sigma2_ = 0.0;
  Eigen::VectorXd beta_;
  Eigen::VectorXd weights_;  // (R + lambda I)^{-1} (z - F beta)
  Eigen::LLT<Eigen::MatrixXd> correlation_llt_;
  Eigen::LLT<Eigen::MatrixXd> trend_llt_;  // F^T (R + lambda I)^{-1} F
};

}  // namespace fsidoe::surrogates
