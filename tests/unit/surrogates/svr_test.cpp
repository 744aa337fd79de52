#include "surrogates/svr.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "tests/unit/surrogates/test_data.hpp"

using fsidoe::surrogates::testing::error_of;

namespace fs = fsidoe::surrogates;
namespace ft = fsidoe::surrogates::testing;

namespace {

const fs::UnitBox kUnit2(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());

const fs::SvrKind kKinds[] = {fs::SvrKind::svr1, fs::SvrKind::svr2, fs::SvrKind::svr3,
                              fs::SvrKind::svr4, fs::SvrKind::svr5, fs::SvrKind::svr6};

// The coefficient of training point i (0 when it is not a support vector).
double coefficient_of(const fs::Svr& svr, const Eigen::RowVectorXd& u) {
  for (Eigen::Index j = 0; j < svr.support_vectors().rows(); ++j)
    if (svr.support_vectors().row(j) == u) return svr.coefficients()[j];
  return 0.0;
}

}  // namespace

TEST(Kernels, KnownValues) {
  const Eigen::RowVector2d u(0.2, 0.7), v(0.5, 0.3);
  const double spline = (1 + 0.1 + 0.5 * 0.1 * 0.2 - 0.008 / 6) * (1 + 0.21 + 0.5 * 0.21 * 0.3 - 0.027 / 6);
  EXPECT_NEAR(fs::kernel_matrix(fs::KernelType::linear_spline, u, v, 0.0)(0, 0), spline, 1e-15);
  const double dist2 = 0.09 + 0.16, sigma = 0.6;
  EXPECT_NEAR(fs::kernel_matrix(fs::KernelType::gaussian, u, v, sigma)(0, 0),
              std::exp(-dist2 / (2 * sigma * sigma)), 1e-15);
  EXPECT_NEAR(fs::kernel_matrix(fs::KernelType::exponential, u, v, sigma)(0, 0),
              std::exp(-std::sqrt(dist2) / (2 * sigma * sigma)), 1e-15);
}

TEST(Kernels, GramMatricesArePositiveSemiDefinite) {
  const Eigen::MatrixXd U = ft::uniform_points(60, 3, 21);
  for (fs::KernelType type :
       {fs::KernelType::linear_spline, fs::KernelType::exponential, fs::KernelType::gaussian})
    for (double sigma : {0.1, 0.5, 2.0}) {
      const Eigen::MatrixXd K = fs::kernel_matrix(type, U, U, sigma);
      ASSERT_LT((K - K.transpose()).cwiseAbs().maxCoeff(), 1e-14);
      const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
      EXPECT_GE(eig.minCoeff(), -1e-12 * eig.maxCoeff()) << fs::kernel_name(type) << " sigma " << sigma;
    }
}

TEST(Svr, NamesAndVariants) {
  for (int k = 0; k < 6; ++k) {
    const fs::Svr svr(kKinds[k]);
    EXPECT_EQ(svr.name(), "SVR" + std::to_string(k + 1));
    EXPECT_EQ(fs::svr_kind_from_name(svr.name()), kKinds[k]);
    EXPECT_EQ(svr.full(), k % 2 == 0);
    EXPECT_EQ(svr.kernel(), k < 2 ? fs::KernelType::linear_spline
                                  : (k < 4 ? fs::KernelType::exponential : fs::KernelType::gaussian));
  }
  EXPECT_FALSE(fs::svr_kind_from_name("SVR7").has_value());
}

TEST(Svr, TrainingResidualsStayInsideTheTube) {
  const Eigen::MatrixXd X = ft::maximin_design(25, 2, 31);
  const Eigen::VectorXd y = ft::smooth_values(X);
  const double sd = std::sqrt((y.array() - y.mean()).square().mean());
  for (fs::SvrKind kind : kKinds) {
    fs::Svr svr(kind);
    svr.fit(X, y, kUnit2);
    EXPECT_DOUBLE_EQ(svr.c(), svr.full() ? svr.options().full_c : 3.0) << svr.name();  // z has std 1
    const Eigen::VectorXd r = (y - svr.predict(X)) / sd;
    const double tube = svr.options().epsilon + svr.options().solver_tolerance;
    int bounded = 0;
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      const double a = coefficient_of(svr, X.row(i));
      ASSERT_LE(std::abs(a), svr.c() * (1 + 1e-12));
      // Only points whose coefficient sits at the bound C may lie outside the tube.
      if (std::abs(a) >= svr.c() * (1 - 1e-9)) {
        ++bounded;
        continue;
      }
      EXPECT_LE(std::abs(r[i]), tube) << svr.name() << " point " << i;
    }
    if (svr.full()) {
      EXPECT_EQ(bounded, 0) << svr.name();
    }
  }
}

TEST(Svr, SigmaIsTheGridPointWithTheLeastPress) {
  const Eigen::MatrixXd X = ft::maximin_design(15, 2, 41);
  const Eigen::VectorXd y = ft::smooth_values(X);
  for (fs::SvrKind kind : {fs::SvrKind::svr3, fs::SvrKind::svr6}) {
    fs::Svr svr(kind);
    svr.fit(X, y, kUnit2);
    bool found = false;
    for (double s : svr.options().sigma_grid) {
      fs::SvrOptions one;
      one.sigma_grid = {s};
      fs::Svr single(kind, one);
      single.fit(X, y, kUnit2);
      EXPECT_GE(single.standardized_press(), svr.standardized_press() - 1e-15);
      if (single.sigma() == svr.sigma()) {
        found = true;
        EXPECT_EQ(single.loo_residuals(), svr.loo_residuals());
      }
    }
    EXPECT_TRUE(found) << svr.name();
  }
}

TEST(Svr, LeaveOneOutResidualsComeFromRefits) {
  // On exactly linear data the linear spline kernel reproduces the function from any 14 of 15 points
  // up to the tube, so every leave-one-out residual is small; on a kinked function they are not.
  const Eigen::MatrixXd X = ft::maximin_design(15, 2, 42);
  const Eigen::VectorXd linear = (1.0 + 2.0 * X.col(0).array() - X.col(1).array()).matrix();
  fs::Svr svr(fs::SvrKind::svr1);
  svr.fit(X, linear, kUnit2);
  EXPECT_LT(svr.standardized_press(), 0.05);
  const Eigen::VectorXd kinked = (X.col(0).array() - 0.5).abs().matrix();
  svr.fit(X, kinked, kUnit2);
  const Eigen::VectorXd training = (kinked - svr.predict(X)).cwiseAbs();
  EXPECT_GT(svr.loo_residuals().cwiseAbs().maxCoeff(), 5.0 * training.maxCoeff());
}

TEST(Svr, FitsASmoothFunction) {
  const Eigen::MatrixXd X = ft::maximin_design(30, 2, 51);
  const Eigen::MatrixXd T = ft::uniform_points(1000, 2, 52);
  for (fs::SvrKind kind : {fs::SvrKind::svr1, fs::SvrKind::svr5}) {
    fs::Svr svr(kind);
    svr.fit(X, ft::smooth_values(X), kUnit2);
    EXPECT_LT(ft::normalized_rms_error(svr.predict(T), ft::smooth_values(T)), 0.06) << svr.name();
  }
}

TEST(Svr, KFoldAboveTheLeaveOneOutLimit) {
  const Eigen::MatrixXd X = ft::maximin_design(40, 2, 61);
  const Eigen::VectorXd y = ft::smooth_values(X);
  fs::Svr loo(fs::SvrKind::svr5);
  loo.fit(X, y, kUnit2);
  // As many folds as points is leave-one-out again, whatever the shuffle.
  fs::SvrOptions o;
  o.loo_max_points = 20;
  o.folds = 40;
  fs::Svr as_many(fs::SvrKind::svr5, o);
  as_many.fit(X, y, kUnit2);
  EXPECT_EQ(as_many.loo_residuals(), loo.loo_residuals());
  // Five folds train on 32 points instead of 39: a different, larger error estimate.
  o.folds = 5;
  fs::Svr five(fs::SvrKind::svr5, o);
  five.fit(X, y, kUnit2);
  EXPECT_GT(five.standardized_press(), loo.standardized_press());
}

TEST(Svr, Errors) {
  const Eigen::MatrixXd X = ft::maximin_design(10, 2, 71);
  const Eigen::VectorXd y = ft::smooth_values(X);
  EXPECT_EQ(error_of([&] { fs::Svr(fs::SvrKind::svr1).fit(X.topRows(2), y.head(2), kUnit2); }),
            "SVR1: needs at least 3 points, got 2");
  fs::SvrOptions o;
  o.epsilon = 0.0;
  EXPECT_EQ(error_of([&] { fs::Svr(fs::SvrKind::svr3, o).fit(X, y, kUnit2); }), "SVR3: epsilon must be > 0");
  o = {};
  o.sigma_grid = {0.1, -1.0};
  EXPECT_EQ(error_of([&] { fs::Svr(fs::SvrKind::svr5, o).fit(X, y, kUnit2); }),
            "SVR5: every sigma must be positive and finite");
  o = {};
  o.full_c = -1.0;
  EXPECT_EQ(error_of([&] { fs::Svr(fs::SvrKind::svr1, o).fit(X, y, kUnit2); }), "SVR1: full_c must be > 0");
  o = {};
  o.solver_tolerance = 0.0;
  EXPECT_EQ(error_of([&] { fs::Svr(fs::SvrKind::svr1, o).fit(X, y, kUnit2); }),
            "SVR1: solver_tolerance must be > 0");
  o = {};
  o.sigma_grid.clear();
  EXPECT_EQ(error_of([&] { fs::Svr(fs::SvrKind::svr6, o).fit(X, y, kUnit2); }),
            "SVR6: the sigma grid is empty");
  o = {};
  o.folds = 1;
  EXPECT_EQ(error_of([&] { fs::Svr(fs::SvrKind::svr2, o).fit(X, y, kUnit2); }),
            "SVR2: folds must be at least 2");
  fs::Svr svr(fs::SvrKind::svr4);
  svr.fit(X, y, kUnit2);
  nlohmann::json j = svr.to_json();
  j["model"].erase("bias");
  EXPECT_EQ(error_of([&] { fs::Surrogate::from_json(j); }), "SVR4 JSON: missing \"bias\"");
  j = svr.to_json();
  j["model"]["coefficients"].push_back(1.0);
  EXPECT_EQ(error_of([&] { fs::Surrogate::from_json(j); }),
            "SVR4 JSON: " + std::to_string(svr.coefficients().size() + 1) + " coefficients for " +
                std::to_string(svr.support_vectors().rows()) + " support vectors");
}

TEST(Svr, JsonRoundTripPredictsBitIdentically) {
  const Eigen::MatrixXd X = ft::maximin_design(12, 2, 81);
  const Eigen::MatrixXd T = ft::uniform_points(500, 2, 82);
  for (fs::SvrKind kind : kKinds) {
    fs::Svr svr(kind);
    svr.fit(X, ft::smooth_values(X), kUnit2);
    const std::unique_ptr<fs::Surrogate> back =
        fs::Surrogate::from_json(nlohmann::json::parse(svr.to_json().dump()));
    EXPECT_EQ(back->name(), svr.name());
    EXPECT_TRUE((svr.predict(T).array() == back->predict(T).array()).all()) << svr.name();
  }
}
