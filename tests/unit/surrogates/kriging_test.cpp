#include "surrogates/kriging.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <vector>

#include "tests/unit/surrogates/test_data.hpp"

using fsidoe::surrogates::testing::error_of;

namespace fs = fsidoe::surrogates;
namespace ft = fsidoe::surrogates::testing;

namespace {

const fs::UnitBox kUnit2(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());

Eigen::VectorXd standardized(const Eigen::VectorXd& y) {
  return (y.array() - y.mean()) / std::sqrt((y.array() - y.mean()).square().mean());
}

}  // namespace

TEST(Kriging, InterpolatesTrainingDataWithoutNugget) {
  const Eigen::MatrixXd X = ft::maximin_design(15, 2, 11);
  const Eigen::VectorXd y = ft::smooth_values(X);
  fs::Kriging krg;
  krg.fit(X, y, kUnit2);
  ASSERT_EQ(krg.nugget(), 0.0);
  EXPECT_LT((krg.predict(X) - y).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(krg.predict_variance(X).maxCoeff(), 1e-9 * krg.process_variance() * 4.0);
}

TEST(Kriging, RecoversBraninOn30PointMaximinDesign) {
  const Eigen::MatrixXd X = ft::branin_inputs(ft::maximin_design(30, 2, 2024));
  const Eigen::MatrixXd T = ft::branin_inputs(ft::uniform_points(1000, 2, 99));
  const fs::UnitBox box(Eigen::Vector2d(-5.0, 0.0), Eigen::Vector2d(10.0, 15.0));
  fs::Kriging krg;
  krg.fit(X, ft::branin_values(X), box);
  const double nrmse = ft::normalized_rms_error(krg.predict(T), ft::branin_values(T));
  EXPECT_LT(nrmse, 0.05);
  EXPECT_TRUE((krg.theta().array() > 0.0).all());
}

TEST(Kriging, ClosedFormLooEqualsBruteForceAtFixedTheta) {
  const Eigen::MatrixXd X = ft::maximin_design(14, 2, 5);
  const Eigen::VectorXd y = ft::smooth_values(X);
  fs::KrigingOptions closed;
  closed.theta = Eigen::Vector2d(3.0, 7.0);
  fs::KrigingOptions brute = closed;
  brute.loo = fs::LooMethod::brute_force;
  fs::Kriging a(closed), b(brute);
  a.fit(X, y, kUnit2);
  b.fit(X, y, kUnit2);
  const Eigen::VectorXd e = a.loo_residuals();
  ASSERT_GT(e.cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((e - b.loo_residuals()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Kriging, ClosedFormLooEqualsBruteForceAtFittedThetaIn3D) {
  const Eigen::MatrixXd X = ft::maximin_design(25, 3, 8);
  const Eigen::VectorXd y = ft::smooth_values(X);
  fs::Kriging a;
  a.fit(X, y);
  fs::KrigingOptions brute;
  brute.theta = a.theta();
  brute.nugget = a.nugget();
  brute.loo = fs::LooMethod::brute_force;
  fs::Kriging b(brute);
  b.fit(X, y);
  EXPECT_LT((a.loo_residuals() - b.loo_residuals()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Kriging, MaximumLikelihoodBeatsEveryGridPoint) {
  const Eigen::MatrixXd U = ft::maximin_design(20, 2, 3);
  const Eigen::VectorXd y = ft::smooth_values(U);
  const Eigen::VectorXd z = standardized(y);
  for (fs::KrigingLikelihood likelihood :
       {fs::KrigingLikelihood::restricted, fs::KrigingLikelihood::profile}) {
    fs::KrigingOptions o;
    o.likelihood = likelihood;
    fs::Kriging krg(o);
    krg.fit(U, y, kUnit2);
    const double best = fs::Kriging::negative_log_likelihood(U, z, krg.theta(), {}, likelihood);
    for (double a = -2.0; a <= 3.0; a += 0.25)
      for (double b = -2.0; b <= 3.0; b += 0.25) {
        const Eigen::Vector2d theta(std::pow(10.0, a), std::pow(10.0, b));
        EXPECT_LE(best, fs::Kriging::negative_log_likelihood(U, z, theta, {}, likelihood) + 1e-6)
            << a << " " << b;
      }
  }
}

// The restricted likelihood is the likelihood of the error contrasts W^T z, W an orthonormal basis of the
// complement of the trend's columns (Harville 1974): -2 log L = m log(sigma^2) + log det(W^T K W) with
// sigma^2 = z^T W (W^T K W)^-1 W^T z / m, m = n - d - 1, which differs from ours by log det(F^T F) alone.
TEST(Kriging, RestrictedLikelihoodIsTheLikelihoodOfTheErrorContrasts) {
  const Eigen::MatrixXd U = ft::maximin_design(15, 2, 21);
  const Eigen::VectorXd z = standardized(ft::smooth_values(U));
  const Eigen::Index n = U.rows(), p = 3;
  Eigen::MatrixXd F(n, p);
  F << Eigen::VectorXd::Ones(n), U;
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(F).householderQ();
  const Eigen::MatrixXd W = Q.rightCols(n - p);
  for (const Eigen::Vector2d& theta : {Eigen::Vector2d(2.0, 9.0), Eigen::Vector2d(0.3, 40.0)}) {
    Eigen::MatrixXd K(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        K(i, j) = std::exp(-(theta.array() * (U.row(i) - U.row(j)).transpose().array().square()).sum());
    const Eigen::LLT<Eigen::MatrixXd> contrasts(W.transpose() * K * W);
    const Eigen::VectorXd wz = W.transpose() * z;
    const double sigma2 = wz.dot(contrasts.solve(wz)) / static_cast<double>(n - p);
    const double log_det = 2.0 * contrasts.matrixLLT().diagonal().array().log().sum();
    const double expected =
        static_cast<double>(n - p) * std::log(sigma2) + log_det + std::log((F.transpose() * F).determinant());
    EXPECT_NEAR(fs::Kriging::negative_log_likelihood(U, z, theta, 0.0), expected, 1e-9 * std::abs(expected));

    fs::KrigingOptions o;
    o.theta = theta;
    o.nugget = 0.0;
    fs::Kriging krg(o);
    krg.fit(U, z, kUnit2);
    EXPECT_NEAR(krg.process_variance(), sigma2, 1e-10 * sigma2);  // z is already standardized
    o.likelihood = fs::KrigingLikelihood::profile;
    fs::Kriging profile(o);
    profile.fit(U, z, kUnit2);
    EXPECT_NEAR(profile.process_variance(), sigma2 * static_cast<double>(n - p) / static_cast<double>(n),
                1e-10 * sigma2);
  }
}

// A nugget that jumped from 0 to a fixed step where the correlation matrix crossed the conditioning
// threshold made the likelihood jump (by ~10 on these data) and kept the optimizer out of the region of
// Branin's optimum. Now the step where the nugget switches on is like its neighbours.
TEST(Kriging, LikelihoodIsContinuousWhereTheNuggetSwitchesOn) {
  const Eigen::MatrixXd U = ft::maximin_design(30, 2, 2024);
  const Eigen::VectorXd z = standardized(ft::branin_values(ft::branin_inputs(U)));
  std::vector<double> value, nugget;
  for (int i = 0; i <= 100; ++i) {
    const double s = std::pow(10.0, 0.3 - 0.4 * i / 100.0);  // from well to ill conditioned
    fs::KrigingOptions fixed;
    fixed.theta = s * Eigen::Vector2d(4.4, 0.026);  // through the optimum
    fs::Kriging krg(fixed);
    krg.fit(U, z, kUnit2);
    nugget.push_back(krg.nugget());
    value.push_back(fs::Kriging::negative_log_likelihood(U, z, *fixed.theta));
  }
  const auto on = std::find_if(nugget.begin(), nugget.end(), [](double v) { return v > 0.0; });
  ASSERT_TRUE(on != nugget.end() && on - nugget.begin() > 2 && nugget.end() - on > 2);
  const std::size_t i = static_cast<std::size_t>(on - nugget.begin());
  const double step = std::abs(value[i] - value[i - 1]);
  const double neighbours =
      std::max(std::abs(value[i - 1] - value[i - 2]), std::abs(value[i + 1] - value[i]));
  EXPECT_LT(step, 2.0 * neighbours) << "at the nugget's switch-on, step " << i;
}

// scikit-learn's GaussianProcessRegressor (RBF, restarts) scores 0.0156 on these data with brute-force
// leave-one-out and 0.0135 at its fitted kernel (bench/surrogates); the profile likelihood with a jumping
// nugget scored 0.0186 here, the restricted one with the continuous nugget 0.0039.
TEST(Kriging, LeaveOneOutOnBranin30IsBelowScikitLearnGpr) {
  const Eigen::MatrixXd U = ft::maximin_design(30, 2, 2024);
  const Eigen::VectorXd y = ft::branin_values(ft::branin_inputs(U));
  fs::Kriging krg;
  krg.fit(U, y, kUnit2);
  EXPECT_GT(krg.nugget(), 0.0);  // the optimum is in the ill-conditioned region
  EXPECT_LT(krg.standardized_press(), 0.0135);
  fs::KrigingOptions brute;
  brute.theta = krg.theta();
  brute.nugget = krg.nugget();
  brute.loo = fs::LooMethod::brute_force;
  fs::Kriging b(brute);
  b.fit(U, y, kUnit2);
  // At condition ~1e12 both stay within 2e-5 of the RMS of the residuals from 45-digit arithmetic.
  EXPECT_LT((krg.loo_residuals() - b.loo_residuals()).cwiseAbs().maxCoeff(), 1e-4 * krg.press());
}

TEST(Kriging, VarianceIsNonNegativeAndGrowsAwayFromData) {
  const Eigen::MatrixXd X = ft::maximin_design(12, 2, 4);
  fs::Kriging krg;
  krg.fit(X, ft::smooth_values(X), kUnit2);
  ASSERT_TRUE(krg.has_variance());
  const Eigen::VectorXd v = krg.predict_variance(ft::uniform_points(3000, 2, 5));
  EXPECT_GE(v.minCoeff(), 0.0);
  EXPECT_GT(v.maxCoeff(), 1e-6);
  // Extrapolating far outside the box is much less certain than inside it.
  EXPECT_GT(krg.predict_variance(Eigen::RowVector2d(3.0, 3.0))[0], v.maxCoeff());
}

TEST(Kriging, NuggetGrowsWhenCorrelationMatrixIsSingular) {
  Eigen::MatrixXd X = ft::maximin_design(10, 2, 6);
  X(9, 0) = X(8, 0) + 1e-12;  // numerically the same point as row 8
  X(9, 1) = X(8, 1);
  const Eigen::VectorXd y = ft::smooth_values(X);
  fs::KrigingOptions fixed;
  fixed.theta = Eigen::Vector2d(1.0, 1.0);
  fs::Kriging krg(fixed);
  krg.fit(X, y, kUnit2);
  EXPECT_GT(krg.nugget(), 0.0);
  EXPECT_LT(krg.nugget(), 1e-6);
  EXPECT_TRUE(krg.predict(ft::uniform_points(100, 2, 1)).allFinite());
  EXPECT_GE(krg.predict_variance(X).minCoeff(), 0.0);

  fixed.nugget = 0.0;
  EXPECT_EQ(error_of([&] { fs::Kriging(fixed).fit(X, y, kUnit2); }),
            "KRG: the correlation matrix with the fixed nugget 0 is not positive definite");
}

TEST(Kriging, Errors) {
  const Eigen::MatrixXd X = ft::maximin_design(8, 2, 9);
  const Eigen::VectorXd y = ft::smooth_values(X);
  EXPECT_EQ(error_of([&] { fs::Kriging().fit(X.topRows(3), y.head(3), kUnit2); }),
            "KRG: a linear trend in 2 inputs needs at least 4 points (one more for leave-one-out), got 3");
  fs::KrigingOptions o;
  o.theta = Eigen::Vector3d(1, 1, 1);
  EXPECT_EQ(error_of([&] { fs::Kriging(o).fit(X, y, kUnit2); }), "KRG: 3 fixed theta values for 2 inputs");
  o.theta = Eigen::Vector2d(1, -1);
  EXPECT_EQ(error_of([&] { fs::Kriging(o).fit(X, y, kUnit2); }),
            "KRG: every fixed theta must be positive and finite");
  o = {};
  o.log10_theta_upper = -3.0;
  EXPECT_EQ(error_of([&] { fs::Kriging(o).fit(X, y, kUnit2); }),
            "KRG: log10_theta_lower must be below log10_theta_upper");
  Eigen::MatrixXd line(6, 2);
  for (int i = 0; i < 6; ++i) line.row(i) << 0.1 * i, 0.2 * i;
  EXPECT_EQ(error_of([&] { fs::Kriging().fit(line, ft::smooth_values(line), kUnit2); }),
            "KRG: the points do not determine a linear trend (they lie in a lower-dimensional plane)");
}

TEST(Kriging, OneInputUsesLineSearch) {
  Eigen::MatrixXd X(8, 1);
  for (int i = 0; i < 8; ++i) X(i, 0) = i / 7.0;
  const Eigen::VectorXd y = (4.0 * X.col(0).array()).sin().matrix();
  fs::Kriging krg;
  krg.fit(X, y);
  Eigen::MatrixXd T(50, 1);
  for (int i = 0; i < 50; ++i) T(i, 0) = i / 49.0;
  EXPECT_LT((krg.predict(T) - (4.0 * T.col(0).array()).sin().matrix()).cwiseAbs().maxCoeff(), 2e-2);
}

TEST(Kriging, JsonRoundTripPredictsBitIdentically) {
  const Eigen::MatrixXd X = ft::maximin_design(12, 2, 10);
  fs::Kriging krg;
  krg.fit(X, ft::smooth_values(X), kUnit2);
  const std::unique_ptr<fs::Surrogate> back =
      fs::Surrogate::from_json(nlohmann::json::parse(krg.to_json().dump()));
  const Eigen::MatrixXd T = ft::uniform_points(500, 2, 12);
  EXPECT_TRUE((krg.predict(T).array() == back->predict(T).array()).all());
  EXPECT_TRUE((krg.predict_variance(T).array() == back->predict_variance(T).array()).all());
  EXPECT_EQ(back->to_json(), krg.to_json());

  nlohmann::json j = krg.to_json();
  j["model"].erase("weights");
  EXPECT_EQ(error_of([&] { fs::Surrogate::from_json(j); }), "KRG JSON: missing \"weights\"");
  j = krg.to_json();
  j["model"]["beta"].erase(0);
  EXPECT_EQ(error_of([&] { fs::Surrogate::from_json(j); }),
            "KRG JSON: theta, beta and weights do not match the points and inputs");
  j = krg.to_json();
  j["model"]["points"][0].erase(0);
  EXPECT_EQ(error_of([&] { fs::Surrogate::from_json(j); }),
            "KRG JSON points: row 0 has 1 values, expected 2");
}

// The reference campaign's design (face-centred central composite + one fill point) on Branin: the
// restricted likelihood's theta leaves the trend's 3 degrees of freedom out of sigma^2 and lands on a
// smoother, far better model than the profile likelihood's (scikit-learn GPR at its fitted kernel: 0.765).
TEST(Kriging, RestrictedLikelihoodBeatsProfileOnTheTenPointFccd) {
  Eigen::MatrixXd U(10, 2);
  U << 0, 0, 0.5, 0, 1, 0, 0, 0.5, 0.5, 0.5, 1, 0.5, 0, 1, 0.5, 1, 1, 1, 0.25, 0.75;
  const Eigen::VectorXd y = ft::branin_values(ft::branin_inputs(U));
  fs::Kriging restricted;
  restricted.fit(U, y, kUnit2);
  fs::KrigingOptions o;
  o.likelihood = fs::KrigingLikelihood::profile;
  fs::Kriging profile(o);
  profile.fit(U, y, kUnit2);
  EXPECT_LT(restricted.standardized_press(), 0.2);
  EXPECT_GT(profile.standardized_press(), 0.7);
  const Eigen::MatrixXd T = ft::uniform_points(1000, 2, 8);
  const Eigen::VectorXd truth = ft::branin_values(ft::branin_inputs(T));
  EXPECT_LT(ft::normalized_rms_error(restricted.predict(T), truth),
            0.5 * ft::normalized_rms_error(profile.predict(T), truth));
}
