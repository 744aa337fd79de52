#include "solver/fluid/panel2d/frozen_wake.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

using Eigen::VectorXd;
using fsidoe::fluid::add_induced_velocity;
using fsidoe::fluid::FrozenWake;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A rolled-up-looking wake of 600 vortices from wake_start on behind a slightly cambered 40-panel body.
struct Scene {
  VectorXd x, y, gamma, body_x, body_y, px, py;
};

Scene make_scene(double target_offset, double wake_start = 1.0) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-1, 1);
  Scene s;
  const int wake = 600, panels = 40;
  s.x.resize(wake);
  s.y.resize(wake);
  s.gamma.resize(wake);
  for (int k = 0; k < wake; ++k) {
    s.x(k) = wake_start + 0.004 * (wake - k) + 0.001 * jitter(rng);
    s.y(k) = 0.2 * std::sin(3.0 * s.x(k)) + 0.002 * jitter(rng);
    s.gamma(k) = 0.01 * jitter(rng);
  }
  s.body_x.resize(panels + 1);
  s.body_y.resize(panels + 1);
  for (int i = 0; i <= panels; ++i) {
    s.body_x(i) = static_cast<double>(i) / panels;
    s.body_y(i) = 0.05 * std::sin(2.0 * s.body_x(i));
  }
  s.px.resize(panels);
  s.py.resize(panels);
  for (int i = 0; i < panels; ++i) {
    s.px(i) = (i + 0.75) / panels + 0.005 * jitter(rng);
    s.py(i) = 0.05 * std::sin(2.0 * s.px(i)) + target_offset * jitter(rng);
  }
  return s;
}

}  // namespace

TEST(FrozenWake, ExpansionsMatchTheDirectSumToRoundOff) {
  // Wakes that start at the trailing edge (near, segment-far and body-far vortices) and far downstream
  // (all through the body's shifted expansion), with point vortices and with blobs.
  for (const auto& [core2, wake_start] : {std::pair{0.0, 1.0}, {2.5e-5, 1.0}, {2.5e-5, 3.0}}) {
    const Scene s = make_scene(0.01, wake_start);
    const FrozenWake wake(s.x, s.y, s.gamma, core2, s.body_x, s.body_y, 0.03);
    VectorXd u = VectorXd::Zero(40), v = VectorXd::Zero(40), u_direct = u, v_direct = v;
    wake.add_velocity(s.px, s.py, u.data(), v.data());
    add_induced_velocity(s.x.data(), s.y.data(), s.gamma.data(), s.x.size(), s.px.data(), s.py.data(), 40,
                         core2, u_direct.data(), v_direct.data());
    const double scale = u_direct.cwiseAbs().maxCoeff() + v_direct.cwiseAbs().maxCoeff();
    EXPECT_GT(scale, 1e-3);
    EXPECT_LT((u - u_direct).cwiseAbs().maxCoeff(), 1e-14 * scale)
        << "core² " << core2 << ", start " << wake_start;
    EXPECT_LT((v - v_direct).cwiseAbs().maxCoeff(), 1e-14 * scale)
        << "core² " << core2 << ", start " << wake_start;
  }
}

TEST(FrozenWake, TargetsOffTheBodyGetTheDirectSum) {
  const Scene s = make_scene(0.2);  // far outside the 0.001 margin
  const FrozenWake wake(s.x, s.y, s.gamma, 2.5e-5, s.body_x, s.body_y, 0.001);
  VectorXd u = VectorXd::Zero(40), v = VectorXd::Zero(40), u_direct = u, v_direct = v;
  wake.add_velocity(s.px, s.py, u.data(), v.data());
  add_induced_velocity(s.x.data(), s.y.data(), s.gamma.data(), s.x.size(), s.px.data(), s.py.data(), 40,
                       2.5e-5, u_direct.data(), v_direct.data());
  EXPECT_EQ(u, u_direct);
  EXPECT_EQ(v, v_direct);
}

TEST(FrozenWake, BlobIsSolidBodyInsideAndAPointVortexBeyondSixCores) {
  const double x0 = 0.3, y0 = -0.2, gamma = 0.7, core = 0.01;
  const auto velocity = [&](double dx, double dy) {
    const double tx = x0 + dx, ty = y0 + dy;
    double u = 0, v = 0;
    add_induced_velocity(&x0, &y0, &gamma, 1, &tx, &ty, 1, core * core, &u, &v);
    return std::pair{u, v};
  };
  // Clockwise: above the vortex the flow goes +x, to its right −y.
  const auto [u_far, v_far] = velocity(0, 7 * core);
  EXPECT_DOUBLE_EQ(u_far, gamma / (2 * kPi * 7 * core));
  EXPECT_EQ(v_far, 0.0);
  const auto [u_right, v_right] = velocity(0.1, 0);
  EXPECT_NEAR(v_right, -gamma / (2 * kPi * 0.1), 1e-15);
  EXPECT_EQ(u_right, 0.0);
  // Near the centre, u ≈ Γ r / (2π δ²); the vortex does not move itself.
  const auto [u_near, v_near] = velocity(0, 1e-4 * core);
  EXPECT_NEAR(u_near / (gamma * 1e-4 * core / (2 * kPi * core * core)), 1.0, 1e-6);
  const auto [u_self, v_self] = velocity(0, 0);
  EXPECT_EQ(u_self, 0.0);
  EXPECT_EQ(v_self, 0.0);
}
