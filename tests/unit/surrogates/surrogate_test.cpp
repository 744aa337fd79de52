// Data validation, the unit box and JSON errors shared by every member.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "surrogates/kriging.hpp"
#include "surrogates/prs.hpp"
#include "surrogates/svr.hpp"
#include "tests/unit/surrogates/test_data.hpp"

using fsidoe::surrogates::testing::error_of;

namespace fs = fsidoe::surrogates;

namespace {

Eigen::MatrixXd points() { return fs::testing::uniform_points(12, 2, 7); }

}  // namespace

TEST(UnitBox, MapsBoundsOntoUnitCubeAndBack) {
  const fs::UnitBox box(Eigen::Vector2d(-1.0, 2.0), Eigen::Vector2d(1.0, 6.0));
  Eigen::MatrixXd X(3, 2);
  X << -1.0, 2.0, 1.0, 6.0, 0.0, 8.0;
  Eigen::MatrixXd U(3, 2);
  U << 0.0, 0.0, 1.0, 1.0, 0.5, 1.5;  // outside the box maps outside [0, 1]
  EXPECT_LT((box.to_unit(X) - U).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((box.from_unit(U) - X).cwiseAbs().maxCoeff(), 1e-15);
  const fs::UnitBox back = fs::UnitBox::from_json(box.to_json());
  EXPECT_EQ(back.lower(), box.lower());
  EXPECT_EQ(back.upper(), box.upper());
}

TEST(UnitBox, Errors) {
  EXPECT_EQ(error_of([] { fs::UnitBox(Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 1)); }),
            "UnitBox: input 1 has an empty range (lower bound not below upper bound)");
  EXPECT_EQ(error_of([] { fs::UnitBox(Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 1, 1)); }),
            "UnitBox: 2 lower bounds but 3 upper bounds");
  EXPECT_EQ(error_of([] {
              fs::UnitBox(Eigen::Vector2d(0, -std::numeric_limits<double>::infinity()),
                          Eigen::Vector2d(1, 1));
            }),
            "UnitBox: the bounds of input 1 are not finite");
  EXPECT_EQ(error_of([] { fs::UnitBox(Eigen::VectorXd(0), Eigen::VectorXd(0)); }), "UnitBox: no inputs");
  Eigen::MatrixXd X = points();
  X.col(1).setConstant(3.0);
  EXPECT_EQ(error_of([&] { fs::UnitBox::bounding(X); }),
            "UnitBox: input 1 is constant over the points; give the box explicitly or drop the input");
  const fs::UnitBox box = fs::UnitBox::bounding(points());
  EXPECT_EQ(error_of([&] { box.to_unit(Eigen::MatrixXd::Zero(2, 3)); }),
            "UnitBox: points have 3 inputs, the box has 2");
  EXPECT_EQ(error_of([] {
              fs::UnitBox::from_json(nlohmann::json{{"lower", {0.0}}});
            }),
            "UnitBox: expected an object with \"lower\" and \"upper\"");
}

TEST(Surrogate, TrainingDataErrors) {
  const fs::UnitBox box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  Eigen::MatrixXd X = points();
  Eigen::VectorXd y = fs::testing::smooth_values(X);
  fs::Prs prs;
  EXPECT_EQ(error_of([&] { prs.fit(X, y.head(11), box); }), "fit: 12 input rows but 11 outputs");
  EXPECT_EQ(error_of([&] { prs.fit(Eigen::MatrixXd(X.leftCols(1)), y, box); }),
            "fit: points have 1 inputs, the box has 2");
  Eigen::MatrixXd Xn = X;
  Xn(4, 1) = std::nan("");
  EXPECT_EQ(error_of([&] { prs.fit(Xn, y, box); }), "fit: input 1 of row 4 is nan");
  Eigen::VectorXd yi = y;
  yi[7] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_of([&] { prs.fit(X, yi, box); }), "fit: output of row 7 is inf");
  Eigen::MatrixXd Xd = X;
  Xd.row(9) = Xd.row(2);
  EXPECT_EQ(error_of([&] { prs.fit(Xd, y, box); }),
            "fit: rows 2 and 9 have the same inputs; average their outputs or drop one");
  EXPECT_EQ(error_of([&] { prs.fit(X, Eigen::VectorXd::Constant(12, 2.5), box); }),
            "fit: every output equals 2.5; a constant has nothing to fit");
  EXPECT_FALSE(prs.fitted());
}

TEST(Surrogate, UnfittedMembersRefuseToPredict) {
  fs::Prs prs;
  EXPECT_EQ(error_of([&] { prs.predict(points()); }), "PRS: not fitted");
  EXPECT_EQ(error_of([&] { prs.to_json(); }), "PRS: not fitted");
  prs.fit(points(), fs::testing::smooth_values(points()));
  EXPECT_FALSE(prs.has_variance());
  EXPECT_EQ(error_of([&] { prs.predict_variance(points()); }), "PRS: no prediction variance");
}

TEST(Surrogate, FailedRefitKeepsEarlierFit) {
  fs::Prs prs;
  prs.fit(points(), fs::testing::smooth_values(points()));
  const Eigen::VectorXd before = prs.predict(points());
  EXPECT_THROW(prs.fit(points().topRows(5), fs::testing::smooth_values(points().topRows(5))),
               std::invalid_argument);
  EXPECT_EQ(prs.predict(points()), before);
}

TEST(Surrogate, FromJsonErrors) {
  EXPECT_EQ(error_of([] { fs::Surrogate::from_json(nlohmann::json::array()); }),
            "surrogate JSON: expected an object");
  fs::Prs prs;
  prs.fit(points(), fs::testing::smooth_values(points()));
  nlohmann::json j = prs.to_json();
  j["type"] = "RBF";
  EXPECT_EQ(error_of([&] { fs::Surrogate::from_json(j); }), "surrogate JSON: unknown type \"RBF\"");
  j = prs.to_json();
  j.erase("y_scale");
  EXPECT_EQ(error_of([&] { fs::Surrogate::from_json(j); }), "surrogate JSON: missing \"y_scale\"");
  j = prs.to_json();
  j["y_scale"] = 0.0;
  EXPECT_EQ(error_of([&] { fs::Surrogate::from_json(j); }),
            "surrogate JSON: y_mean must be finite and y_scale finite and > 0");
  j = prs.to_json();
  j["model"]["coefficients"].erase(0);
  EXPECT_EQ(error_of([&] { fs::Surrogate::from_json(j); }),
            "PRS JSON: 5 coefficients, a quadratic in 2 inputs has 6");
}

TEST(Surrogate, CloneIsIndependentCopy) {
  fs::Kriging krg;
  krg.fit(points(), fs::testing::smooth_values(points()));
  const std::unique_ptr<fs::Surrogate> copy = krg.clone();
  const Eigen::MatrixXd T = fs::testing::uniform_points(20, 2, 8);
  EXPECT_EQ(copy->predict(T), krg.predict(T));
  krg.fit(points(), -fs::testing::smooth_values(points()));
  EXPECT_NE(copy->predict(T), krg.predict(T));
}
