#include "surrogates/prs.hpp"

#include <gtest/gtest.h>

#include "tests/unit/surrogates/test_data.hpp"

namespace fs = fsidoe::surrogates;
using fs::testing::uniform_points;

namespace {

Eigen::VectorXd quadratic(const Eigen::MatrixXd& X) {
  const Eigen::ArrayXd a = X.col(0).array(), b = X.col(1).array();
  return (1.0 + 2.0 * a - 3.0 * b + 0.5 * a * a + a * b - 2.0 * b * b).matrix();
}

// Scaled-space points inside [-2, 3] x [10, 20].
Eigen::MatrixXd box_points(int n, unsigned seed) {
  Eigen::MatrixXd X = uniform_points(n, 2, seed);
  X.col(0) = (-2.0 + 5.0 * X.col(0).array()).matrix();
  X.col(1) = (10.0 + 10.0 * X.col(1).array()).matrix();
  return X;
}

const fs::UnitBox kBox(Eigen::Vector2d(-2.0, 10.0), Eigen::Vector2d(3.0, 20.0));

}  // namespace

TEST(Prs, ExactOnQuadraticData) {
  const Eigen::MatrixXd X = box_points(12, 1);
  fs::Prs prs;
  prs.fit(X, quadratic(X), kBox);
  const Eigen::MatrixXd T = box_points(50, 2);
  const Eigen::VectorXd y = quadratic(T);
  EXPECT_LT((prs.predict(T) - y).cwiseAbs().maxCoeff(), 1e-9 * y.cwiseAbs().maxCoeff());
  EXPECT_LT(prs.loo_residuals().cwiseAbs().maxCoeff(), 1e-9 * y.cwiseAbs().maxCoeff());
  EXPECT_EQ(prs.coefficients().size(), 6);
  EXPECT_EQ(prs.num_points(), 12);
  EXPECT_NEAR(prs(T.row(3).transpose()), y[3], 1e-9 * std::abs(y[3]));
}

TEST(Prs, ClosedFormPressEqualsBruteForce) {
  const Eigen::MatrixXd X = box_points(15, 3);
  const Eigen::VectorXd y = quadratic(X) + (3.0 * X.col(0).array()).sin().matrix() * 20.0;
  fs::Prs closed, brute(fs::PrsOptions{fs::LooMethod::brute_force});
  closed.fit(X, y, kBox);
  brute.fit(X, y, kBox);
  const Eigen::VectorXd e = closed.loo_residuals();
  ASSERT_GT(e.cwiseAbs().maxCoeff(), 1e-3);  // the data is not quadratic: PRESS is not trivially 0
  EXPECT_LT((e - brute.loo_residuals()).cwiseAbs().maxCoeff(), 1e-10 * e.cwiseAbs().maxCoeff());
  EXPECT_NEAR(closed.press(), std::sqrt(e.squaredNorm() / 15.0), 1e-14 * closed.press());
  const double sd = std::sqrt((y.array() - y.mean()).square().mean());
  EXPECT_NEAR(closed.standardized_press(), closed.press() / sd, 1e-14);
}

TEST(Prs, FewerPointsThanTermsIsAnError) {
  const Eigen::MatrixXd X = box_points(6, 4);
  fs::Prs prs;
  try {
    prs.fit(X, quadratic(X), kBox);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "PRS: a full quadratic in 2 inputs has 6 terms and needs at least 7 points (one more for "
                 "leave-one-out), got 6");
  }
  EXPECT_FALSE(prs.fitted());
}

TEST(Prs, DegenerateDesignIsAnError) {
  Eigen::MatrixXd X(8, 2);
  for (int i = 0; i < 8; ++i) X.row(i) << -2.0 + 0.5 * i, 10.0 + i;  // all on one line
  try {
    fs::Prs().fit(X, quadratic(X), kBox);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "PRS: the points do not determine a full quadratic in 2 inputs (design matrix rank 3 of 6)");
  }
}

TEST(Prs, JsonRoundTripPredictsBitIdentically) {
  const Eigen::MatrixXd X = box_points(10, 5);
  const Eigen::VectorXd y = quadratic(X) + X.col(0).array().cos().matrix();
  fs::Prs prs;
  prs.fit(X, y, kBox);
  const std::string text = prs.to_json().dump();
  const std::unique_ptr<fs::Surrogate> back = fs::Surrogate::from_json(nlohmann::json::parse(text));
  EXPECT_EQ(back->name(), "PRS");
  const Eigen::MatrixXd T = box_points(200, 6);
  const Eigen::VectorXd a = prs.predict(T), b = back->predict(T);
  for (Eigen::Index i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "point " << i;
  EXPECT_EQ(prs.loo_residuals(), back->loo_residuals());
  EXPECT_EQ(back->to_json().dump(), text);
}

TEST(Prs, PointsThatAloneDetermineATermHaveNoLeaveOneOut) {
  // Four points on y = 0 fix 1, x, x^2; only the three points off the line fix y, xy, y^2, so
  // without any one of them the quadratic is undetermined (leverage 1).
  Eigen::MatrixXd X(7, 2);
  X << 0, 0, 1.0 / 3, 0, 2.0 / 3, 0, 1, 0, 0, 1, 1, 1, 0.5, 0.5;
  const Eigen::VectorXd y =
      (X.col(0).array() + X.col(1).array().square()).matrix() + Eigen::VectorXd::LinSpaced(7, 0, 1);
  const fs::UnitBox unit(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());
  try {
    fs::Prs().fit(X, y, unit);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "PRS: row 4 alone determines a term (leverage 1); leave-one-out is undefined");
  }
  try {
    fs::Prs(fs::PrsOptions{fs::LooMethod::brute_force}).fit(X, y, unit);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(
        e.what(),
        "PRS: without row 4 the points do not determine a full quadratic; leave-one-out is undefined");
  }
}
