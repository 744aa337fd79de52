#include "surrogates/batch_kernels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "surrogates/ensemble.hpp"
#include "tests/unit/surrogates/test_data.hpp"

using fsidoe::surrogates::testing::error_of;

namespace fs = fsidoe::surrogates;
namespace fd = fsidoe::surrogates::detail;
namespace ft = fsidoe::surrogates::testing;

namespace {

// Every instruction set this CPU runs: the baseline always, AVX2 where present.
std::vector<fd::Isa> isas() {
  std::vector<fd::Isa> out = {fd::Isa::baseline};
  if (fd::best_isa() == fd::Isa::avx2) out.push_back(fd::Isa::avx2);
  return out;
}

// The kernels of batch_kernels.hpp one pair at a time with std::exp: the reference.
double naive_kernel(const fd::WeightedKernel& k, const Eigen::RowVectorXd& u, const Eigen::RowVectorXd& v) {
  if (k.type == fs::KernelType::linear_spline) {
    double p = 1.0;
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const double m = std::min(u[i], v[i]);
      p *= 1.0 + u[i] * v[i] + 0.5 * u[i] * v[i] * m - m * m * m / 6.0;
    }
    return p;
  }
  if (k.type == fs::KernelType::exponential) return std::exp(-k.w[0] * (u - v).norm());
  return std::exp(-(k.w.array() * (u - v).transpose().array().square()).sum());
}

const fd::WeightedKernel kKernels[] = {
    {fs::KernelType::gaussian, Eigen::Vector3d(0.3, 40.0, 900.0)},  // KRG-like, anisotropic
    {fs::KernelType::exponential, Eigen::VectorXd::Constant(1, 12.5)},
    {fs::KernelType::linear_spline, Eigen::VectorXd()},
};

}  // namespace

TEST(BatchKernels, ExpWithinFourUlpOfStdExp) {
  std::vector<double> xs = {0.0, -1e-300, -1e-17, -0.3465, -0.3466, -0.5, -1.0, -700.0, -708.0, 1.0, 709.0};
  for (int i = 0; i <= 20000; ++i) xs.push_back(-708.0 * i / 20000.0 + (i % 7) * 1e-3);
  const Eigen::ArrayXd x = Eigen::Map<const Eigen::ArrayXd>(xs.data(), static_cast<Eigen::Index>(xs.size()));
  for (fd::Isa isa : isas()) {
    const Eigen::ArrayXd y = fd::exp_array(x, isa);
    EXPECT_EQ(y[0], 1.0);
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double e = std::exp(x[i]);
      ASSERT_LE(std::abs(y[i] - e), 4.0 * std::numeric_limits<double>::epsilon() * e) << "x = " << x[i];
    }
  }
}

TEST(BatchKernels, ExpIsZeroWhereStdExpIsSubnormal) {
  const Eigen::Array3d x(-708.5, -745.0, -1e6);
  for (fd::Isa isa : isas()) EXPECT_TRUE((fd::exp_array(x, isa) == 0.0).all());
}

TEST(BatchKernels, BlockAndSumMatchThePairwiseKernels) {
  // 300 queries: two full blocks and a partial one; the centres with coefficients of both signs.
  const Eigen::MatrixXd U = ft::uniform_points(300, 3, 4);
  const Eigen::MatrixXd V = ft::uniform_points(37, 3, 5);
  const Eigen::VectorXd c = Eigen::VectorXd::LinSpaced(37, -3.0, 5.0);
  for (const fd::WeightedKernel& k : kKernels)
    for (fd::Isa isa : isas()) {
      const Eigen::MatrixXd K = fd::kernel_block(k, U, V, isa);
      const Eigen::VectorXd s = fd::kernel_sum(k, U, V, c, isa);
      for (Eigen::Index i = 0; i < U.rows(); ++i) {
        double sum = 0.0, scale = 0.0;
        for (Eigen::Index j = 0; j < V.rows(); ++j) {
          const double kij = naive_kernel(k, U.row(i), V.row(j));
          ASSERT_NEAR(K(i, j), kij, 1e-15 * std::max(1.0, kij)) << fs::kernel_name(k.type);
          sum += c[j] * kij;
          scale += std::abs(c[j] * kij);
        }
        ASSERT_NEAR(s[i], sum, 1e-14 * scale) << fs::kernel_name(k.type) << " point " << i;
      }
    }
}

TEST(BatchKernels, AnyBatchGivesTheSameBitsAsOnePointAtATime) {
  const Eigen::MatrixXd U = ft::uniform_points(200, 3, 6);
  const Eigen::MatrixXd V = ft::uniform_points(50, 3, 7);
  const Eigen::VectorXd c = Eigen::VectorXd::LinSpaced(50, 2.0, -1.0);
  for (const fd::WeightedKernel& k : kKernels) {
    const Eigen::VectorXd all = fd::kernel_sum(k, U, V, c);
    for (Eigen::Index i = 0; i < U.rows(); ++i)
      ASSERT_EQ(fd::kernel_sum(k, U.row(i), V, c)[0], all[i]) << fs::kernel_name(k.type);
  }
}

TEST(BatchKernels, BaselineAndAvx2Agree) {
  if (fd::best_isa() != fd::Isa::avx2) GTEST_SKIP() << "no AVX2 on this CPU";
  const Eigen::MatrixXd U = ft::uniform_points(500, 3, 8);
  const Eigen::MatrixXd V = ft::uniform_points(64, 3, 9);
  const Eigen::VectorXd c = Eigen::VectorXd::LinSpaced(64, -1.0, 1.0);
  for (const fd::WeightedKernel& k : kKernels) {
    const Eigen::MatrixXd a = fd::kernel_block(k, U, V, fd::Isa::baseline);
    const Eigen::MatrixXd b = fd::kernel_block(k, U, V, fd::Isa::avx2);
    // Not bit for bit: the AVX2 copy contracts a * b + c into fused multiply-adds.
    EXPECT_LT(((a - b).array().abs() / a.array().abs().max(1.0)).maxCoeff(), 4e-15)
        << fs::kernel_name(k.type);
    EXPECT_LT((fd::kernel_sum(k, U, V, c, fd::Isa::baseline) - fd::kernel_sum(k, U, V, c, fd::Isa::avx2))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-13)
        << fs::kernel_name(k.type);
  }
}

TEST(BatchKernels, Errors) {
  const Eigen::MatrixXd U = Eigen::MatrixXd::Zero(4, 2), V = Eigen::MatrixXd::Zero(3, 3);
  const fd::WeightedKernel gaussian{fs::KernelType::gaussian, Eigen::VectorXd::Ones(2)};
  EXPECT_EQ(error_of([&] { fd::kernel_block(gaussian, U, V); }),
            "batch kernels: queries have 2 inputs, the centres 3");
  EXPECT_EQ(error_of([&] {
              fd::kernel_block({fs::KernelType::gaussian, Eigen::VectorXd::Ones(1)}, U, U);
            }),
            "batch kernels: gaussian needs 2 weights, got 1");
  EXPECT_EQ(error_of([&] { fd::kernel_sum(gaussian, U, U, Eigen::VectorXd::Ones(3)); }),
            "batch kernels: 3 coefficients for 4 centres");
}

// Every member's batch prediction against the same model evaluated one point at a time from its
// parameters with std::exp, on the 4D data of the throughput benchmark (KRG with a fitted anisotropic
// theta, SVR support vectors with coefficients at +-C).
TEST(BatchPrediction, EveryMemberMatchesItsPointwiseFormula) {
  const Eigen::MatrixXd X = ft::maximin_design(60, 4, 7, 20);
  const Eigen::VectorXd y = ft::smooth_values(X);
  const fs::UnitBox box(Eigen::VectorXd::Zero(4), Eigen::VectorXd::Ones(4));
  fs::EnsembleOptions options;
  options.ensemble_press_max_points = 0;
  const fs::Ensemble e = fs::Ensemble::fit(X, y, box, options);
  const Eigen::MatrixXd P = ft::uniform_points(400, 4, 12);
  const fs::EnsemblePrediction p = e.predict(P);
  const double mean = y.mean(), sd = std::sqrt((y.array() - mean).square().mean());

  for (std::size_t m = 0; m < e.size(); ++m) {
    const fs::Surrogate& member = e.member(m);
    const Eigen::VectorXd batch = p.members.col(static_cast<Eigen::Index>(m));
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      ASSERT_EQ(member(P.row(i).transpose()), batch[i]) << member.name();

    const auto* svr = dynamic_cast<const fs::Svr*>(&member);
    if (svr == nullptr) continue;
    const fd::WeightedKernel k = fd::svr_kernel(svr->kernel(), svr->sigma(), 4);
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      double z = svr->bias(), scale = std::abs(svr->bias());
      for (Eigen::Index j = 0; j < svr->support_vectors().rows(); ++j) {
        const double term = svr->coefficients()[j] * naive_kernel(k, P.row(i), svr->support_vectors().row(j));
        z += term;
        scale += std::abs(term);
      }
      ASSERT_NEAR(batch[i], mean + sd * z, 1e-12 * sd * scale) << member.name() << " point " << i;
    }
  }
  EXPECT_LT((p.mean - p.members * e.weights()).cwiseAbs().maxCoeff(), 1e-12 * p.mean.cwiseAbs().maxCoeff());
}

TEST(BatchPrediction, KrigingMatchesItsPointwiseFormula) {
  const Eigen::MatrixXd X = ft::maximin_design(40, 4, 3, 20);
  const Eigen::VectorXd y = ft::smooth_values(X);
  fs::Kriging krg;
  krg.fit(X, y, fs::UnitBox(Eigen::VectorXd::Zero(4), Eigen::VectorXd::Ones(4)));
  // w = (R + lambda I)^-1 (z - F beta) from the fitted theta, nugget and trend, with std::exp.
  const Eigen::Index n = X.rows();
  const double mean = y.mean(), sd = std::sqrt((y.array() - mean).square().mean());
  const fd::WeightedKernel k{fs::KernelType::gaussian, krg.theta()};
  Eigen::MatrixXd R(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      R(i, j) = naive_kernel(k, X.row(i), X.row(j)) + (i == j ? krg.nugget() : 0.0);
  Eigen::MatrixXd F(n, 5);
  F << Eigen::VectorXd::Ones(n), X;
  const Eigen::VectorXd z = (y.array() - mean) / sd;
  const Eigen::VectorXd w = R.ldlt().solve(z - F * krg.trend());

  const Eigen::MatrixXd P = ft::uniform_points(300, 4, 13);
  const Eigen::VectorXd batch = krg.predict(P);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    double zi = krg.trend()[0] + P.row(i).dot(krg.trend().tail(4));
    for (Eigen::Index j = 0; j < n; ++j) zi += w[j] * naive_kernel(k, P.row(i), X.row(j));
    ASSERT_NEAR(batch[i], mean + sd * zi, 1e-9 * sd) << "point " << i;  // w through a different solve
  }
}
