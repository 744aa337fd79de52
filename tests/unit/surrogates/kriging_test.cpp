#include "surrogates/kriging.hpp"

#include <gtest/gtest.h>

#include "test_data.hpp"

using fsidoe::surrogates::testing::error_of;

namespace fs = fsidoe::surrogates;
namespace ft = fsidoe::surrogates::testing;

namespace {

const fs::UnitBox kUnit2(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());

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
  fs::Kriging krg;
  krg.fit(U, y, kUnit2);
  const Eigen::VectorXd z = (y.array() - y.mean()) / std::sqrt((y.array() - y.mean()).square().mean());
  const double best = fs::Kriging::negative_log_likelihood(U, z, krg.theta());
  for (double a = -2.0; a <= 3.0; a += 0.25)
    for (double b = -2.0; b <= 3.0; b += 0.25) {
      const Eigen::Vector2d theta(std::pow(10.0, a), std::pow(10.0, b));
      EXPECT_LE(best, fs::Kriging::negative_log_likelihood(U, z, theta) + 1e-6) << a << " " << b;
    }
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
