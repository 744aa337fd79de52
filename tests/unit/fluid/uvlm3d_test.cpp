// The unsteady vortex-lattice fluid (solver/fluid/uvlm3d) against lifting-surface theory, Garrick's
// plunging plate and the symmetries of a rigid wing flapping in still air.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "solver/fluid/uvlm3d/biot_savart.hpp"
#include "solver/fluid/uvlm3d/uvlm.hpp"
#include "tests/unit/fluid/wing_grid.hpp"

namespace {

using Eigen::Vector3d;
using fsidoe::fluid::uvlm::PanelLoads;
using fsidoe::fluid::uvlm::SurfaceGrid;
using fsidoe::fluid::uvlm::Uvlm;
using fsidoe::fluid::uvlm::UvlmOptions;
using namespace fsidoe::fluid::uvlm::testing;

const double kAlpha = 5 * kPi / 180;

Vector3d segment_velocity(const Vector3d& a, const Vector3d& b, double gamma, double core, const Vector3d& p,
                          bool mirror) {
  fsidoe::fluid::uvlm::Segments s;
  s.add(a, b, gamma, core * core);
  fsidoe::fluid::uvlm::Points target(p);
  double u = 0, v = 0, w = 0;
  fsidoe::fluid::uvlm::add_induced_velocity(s, target, 0, 1, mirror, &u, &v, &w);
  return {u, v, w};
}

// A long segment is a Vatistas (n = 2) line vortex: v_θ = Γ/(2π) · h/√(r_c⁴ + h⁴), right-handed.
TEST(Uvlm3dKernel, LongSegmentIsTheVatistasVortex) {
  const double core = 0.1, length = 1e4;
  for (const double h : {0.02, 0.1, 0.3, 2.0}) {
    const Vector3d v = segment_velocity({0, -length, 0}, {0, length, 0}, 1, core, {0, 0, h}, false);
    const double expected = h / (2 * kPi * std::sqrt(std::pow(core, 4) + std::pow(h, 4)));
    EXPECT_NEAR(v.x(), expected, 1e-6 * expected) << "h = " << h;
    EXPECT_EQ(v.y(), 0);
    EXPECT_NEAR(v.z(), 0, 1e-15);
  }
  // Nothing on the segment's own line, nor at its ends; no NaN there.
  for (const Vector3d& p :
       {Vector3d(0, 0.5, 0), Vector3d(0, length, 0), Vector3d(0, -length, 0), Vector3d(0, 2 * length, 0)}) {
    const Vector3d v = segment_velocity({0, -length, 0}, {0, length, 0}, 1, core, p, false);
    EXPECT_EQ(v.norm(), 0) << p.transpose();
  }
  // A segment of zero length or circulation is left out.
  fsidoe::fluid::uvlm::Segments s;
  s.add({1, 1, 1}, {1, 1, 1}, 1, 0.01);
  s.add({0, 0, 0}, {1, 1, 1}, 0, 0.01);
  EXPECT_EQ(s.size(), 0u);
}

// The mirror adds the image in y = 0 of the symmetric other wing: the reflected segment with the
// opposite circulation.
TEST(Uvlm3dKernel, MirrorAddsTheReflectedSegment) {
  const Vector3d a(0.3, 0.5, 0.2), b(1.1, 1.7, -0.4), p(0.7, 0.4, 0.9);
  const Vector3d ma(a.x(), -a.y(), a.z()), mb(b.x(), -b.y(), b.z());
  const Vector3d with_mirror = segment_velocity(a, b, 1.3, 0.05, p, true);
  const Vector3d explicit_image =
      segment_velocity(a, b, 1.3, 0.05, p, false) + segment_velocity(ma, mb, -1.3, 0.05, p, false);
  EXPECT_LT((with_mirror - explicit_image).norm(), 1e-14);
  // On the mirror plane the flow has no normal component.
  EXPECT_LT(std::abs(segment_velocity(a, b, 1.3, 0.05, {0.7, 0, 0.9}, true).y()), 1e-15);
}

TEST(Uvlm3dKernel, CoreGrowsAsALambOseenVortex) {
  EXPECT_DOUBLE_EQ(fsidoe::fluid::uvlm::grown_core2(0.1, 0, 7), 0.01);
  EXPECT_DOUBLE_EQ(fsidoe::fluid::uvlm::grown_core2(0.1, 1e-3, 10), 0.01 + 4 * 1.25643 * 1e-2);
}

UvlmOptions forward_flight(bool suction) {
  UvlmOptions o;
  o.free_stream << 1, 0, 0;
  o.free_wake = false;  // the planar wake of the linear theories
  o.leading_edge_suction = suction;
  return o;
}

// A rigid wing pitched by alpha, impulsively started at U = 1 and flown until t = distance (in
// chords), the wake held flat; returns the last loads.
PanelLoads steady_loads(const SurfaceGrid& planform, double dt, double distance, bool suction) {
  const SurfaceGrid g = pitched(planform, kAlpha);
  Uvlm fluid(g.chord, g.span, forward_flight(suction), MPI_COMM_WORLD);
  PanelLoads loads;
  const SurfaceGrid at_rest = uniform_velocity(g, Vector3d::Zero());
  while (fluid.time() < distance - 1e-9) {
    loads = fluid.solve(g, at_rest, dt);
    fluid.advance();
  }
  return loads;
}

// Tuck (1993), "Some accurate solutions of the lifting surface integral equation", J. Austral. Math.
// Soc. Ser. B 35, 127–144: his fit of the rectangular flat plate's C_Lα, which reproduces his Table 1
// (4.83848 at AR 10) to 4 digits: C_Lα = 2π − (π/A)(ln A + 2.5620) + (1.404/A²)(ln A + 3.645).
double tuck_lift_slope(double ar) {
  return 2 * kPi - kPi / ar * (std::log(ar) + 2.5620) + 1.404 / (ar * ar) * (std::log(ar) + 3.645);
}

TEST(Uvlm3d, TuckLiftSlopeReproducesHisTable) {
  EXPECT_NEAR(tuck_lift_slope(10), 4.83848, 5e-4);
  EXPECT_NEAR(tuck_lift_slope(20), 5.43349, 5e-4);
}

// Rectangular flat wings at 5°: C_Lα(AR 4) = 3.624, C_Lα(AR 8) = 4.586 (Tuck's lifting-surface values).
TEST(Uvlm3d, SteadyRectangularWingsHaveTheLiftingSurfaceLift) {
  struct Case {
    double ar;
    int chord_panels, span_panels;
  };
  for (const Case c : {Case{4, 8, 16}, Case{8, 6, 32}}) {
    const double semi_span = c.ar / 2;
    const PanelLoads loads =
        steady_loads(rectangle(c.chord_panels + 1, c.span_panels + 1, semi_span), 0.25, 20, false);
    const double cl = loads.total_force.z() / (0.5 * semi_span);
    const double reference = tuck_lift_slope(c.ar) * kAlpha;
    std::printf("AR %g: C_L = %.5f, Tuck %.5f (%+.2f %%)\n", c.ar, cl, reference, 100 * (cl / reference - 1));
    EXPECT_NEAR(cl / reference, 1, 0.03) << "AR " << c.ar;
  }
}

// Elliptic wing, AR 8: the induced drag of the loads (pressure and leading-edge suction, along the
// free stream) is C_L²/(π AR), and C_L is lifting-line's 2πα/(1 + 2/AR) within 3 %.
TEST(Uvlm3d, EllipticWingHasTheMinimumInducedDrag) {
  const double ar = 8, semi_span = 4, root_chord = 4 * 2 * semi_span / (kPi * ar);
  const double area = kPi * root_chord * semi_span / 4;  // the half-wing's
  const PanelLoads loads = steady_loads(ellipse(9, 17, semi_span, root_chord), root_chord / 8, 20, true);
  const double cl = loads.total_force.z() / (0.5 * area), cd = loads.total_force.x() / (0.5 * area);
  const double ideal = cl * cl / (kPi * ar);
  std::printf("elliptic AR 8: C_L = %.5f (lifting line %.5f), C_Di = %.6f, C_L²/(π AR) = %.6f (%+.2f %%)\n",
              cl, 2 * kPi * kAlpha / (1 + 2 / ar), cd, ideal, 100 * (cd / ideal - 1));
  EXPECT_NEAR(cd / ideal, 1, 0.03);
  EXPECT_NEAR(cl / (2 * kPi * kAlpha / (1 + 2 / ar)), 1, 0.03);
  EXPECT_LT(loads.suction_force.x(), 0);  // the suction pulls forward
}

// Katz & Plotkin's impulsively started AR-4 rectangular wing at 5° (sec. 13.13, Fig. 13.34): after
// the start's added-mass spike, C_L rises monotonically to the steady value, faster than the 2D
// Wagner function (Jones' fit: 0.666 at Ut/c = 1), as a finite wing's does; the free wake here.
TEST(Uvlm3d, ImpulsivelyStartedWingRisesToTheSteadyLift) {
  const SurfaceGrid g = pitched(rectangle(5, 9, 2), kAlpha);
  UvlmOptions options = forward_flight(false);
  options.free_wake = true;
  Uvlm fluid(g.chord, g.span, options, MPI_COMM_WORLD);
  const double dt = 1.0 / 8;
  std::vector<double> cl;
  while (fluid.time() < 10 - 1e-9) {
    cl.push_back(fluid.solve(g, uniform_velocity(g, Vector3d::Zero()), dt).total_force.z() / (0.5 * 2));
    fluid.advance();
  }
  const double steady = steady_loads(rectangle(5, 9, 2), 0.25, 20, false).total_force.z() / (0.5 * 2);
  std::printf("impulsive start: C_L/C_L,steady = %.3f (t = %g), %.3f (1), %.3f (2), %.3f (5), %.4f (10)\n",
              cl[0] / steady, dt, cl[7] / steady, cl[15] / steady, cl[39] / steady, cl.back() / steady);
  EXPECT_GT(cl[0], cl[2]);  // the spike of the start
  for (std::size_t k = 3; k < cl.size(); ++k) EXPECT_GE(cl[k], cl[k - 1]) << "step " << k + 1;
  const double wagner = 1 - 0.165 * std::exp(-0.0455 * 2) - 0.335 * std::exp(-0.3 * 2);  // s = 2 half-chords
  EXPECT_GT(cl[7] / steady, wagner);
  EXPECT_LT(cl[7] / steady, 0.97);
  EXPECT_GT(cl[39] / steady, 0.9);
  EXPECT_NEAR(cl.back() / steady, 1, 0.02);
}

// A rigid AR-20 wing plunging with h = h_a cos ωt, leading-edge suction on: the mean thrust of the
// strip at mid-span (the root strip, next to the mirror plane) is Garrick's 2D value within 10 %
// (tests/data/garrick_plunge.csv: h_a/c = 0.02, k = 1: C_T = 1.513215e-3). 24 chordwise panels: the
// thrust converges slowly in them (6, 12, 24: +15.8, +11.4, +9.0 %; in steps per cycle it does not
// move: 40, 80, 160 at 6 panels: +15.8, +15.5, +15.4 %).
TEST(Uvlm3d, HighAspectRatioPlungingWingHasGarricksThrustAtMidSpan) {
  const double k = 1, h_a = 0.02, omega = 2 * k, period = 2 * kPi / omega, dt = period / 40;
  const SurfaceGrid planform = rectangle(25, 21, 10);
  Uvlm fluid(planform.chord, planform.span, forward_flight(true), MPI_COMM_WORLD);
  const int strip_panels = planform.chord - 1, strips = planform.span - 1;
  const double strip_width = planform.at(0, 1).y() - planform.at(0, 0).y();
  double thrust = 0;
  int samples = 0;
  for (int step = 1; step <= 120; ++step) {
    const double t = step * dt;
    const SurfaceGrid g = translated(planform, Vector3d(0, 0, h_a * std::cos(omega * t)));
    const PanelLoads loads =
        fluid.solve(g, uniform_velocity(g, Vector3d(0, 0, -h_a * omega * std::sin(omega * t))), dt);
    fluid.advance();
    if (step > 80) {  // the last of three cycles
      double fx = 0;
      for (int i = 0; i < strip_panels; ++i) fx += loads.force(0, i * strips);
      thrust += -fx / (0.5 * strip_width);
      ++samples;
    }
  }
  thrust /= samples;
  const double garrick = 1.513215e-3;
  std::printf("AR 20 plunge, k = 1: mid-span C_T = %.4e, Garrick %.4e (%+.1f %%)\n", thrust, garrick,
              100 * (thrust / garrick - 1));
  EXPECT_NEAR(thrust / garrick, 1, 0.10);
}

// The study's hover kinematics for a rigid rectangular half-wing of AR 7.65 (chord 1, U_ref = 1,
// so k = 0.56): φ = −φ_a cos ωt, at rest at t = 0.
struct Hover {
  double phi_a = 21 * kPi / 180, semi_span = 3.825;
  double omega = 1 / (4 * semi_span * phi_a) * 2 * kPi;
  int steps_per_cycle = 40;
  double dt() const { return 2 * kPi / omega / steps_per_cycle; }
  double phi(double t) const { return -phi_a * std::cos(omega * t); }
  double phi_dot(double t) const { return phi_a * omega * std::sin(omega * t); }
};

UvlmOptions hover_options(bool suction) {
  UvlmOptions o;
  o.leading_edge_suction = suction;
  return o;
}

// Runs `steps` steps of the hover stroke and returns C_T = T/(½ ρ U_ref² S) per step, T the force
// towards the leading edge (−x).
std::vector<double> hover_thrust(Uvlm& fluid, const Hover& hover, const SurfaceGrid& planform, int steps,
                                 std::vector<double>* vertical = nullptr) {
  std::vector<double> ct;
  for (int s = 0; s < steps; ++s) {
    const double t = fluid.time() + hover.dt();
    const SurfaceGrid g = flapped(planform, hover.phi(t));
    const PanelLoads loads = fluid.solve(g, flapping_velocity(g, hover.phi_dot(t)), hover.dt());
    fluid.advance();
    ct.push_back(-loads.total_force.x() / (0.5 * hover.semi_span));
    if (vertical) vertical->push_back(loads.total_force.z() / (0.5 * hover.semi_span));
  }
  return ct;
}

// Without suction the pressure acts along the normal, which is square to the chord of a rigid plate
// rotating about its root chord: no chordwise force, and both strokes mirror each other.
TEST(Uvlm3d, RigidWingFlappingInStillAirHasNoThrustWithoutSuction) {
  const Hover hover;
  const SurfaceGrid planform = rectangle(5, 9, hover.semi_span);
  Uvlm fluid(planform.chord, planform.span, hover_options(false), MPI_COMM_WORLD);
  std::vector<double> lift;
  const std::vector<double> ct = hover_thrust(fluid, hover, planform, 2 * hover.steps_per_cycle, &lift);
  double mean = 0, mean_lift = 0, peak_lift = 0;
  for (int s = hover.steps_per_cycle; s < 2 * hover.steps_per_cycle; ++s) {
    mean += ct[s] / hover.steps_per_cycle;
    mean_lift += lift[s] / hover.steps_per_cycle;
    peak_lift = std::max(peak_lift, std::abs(lift[s]));
  }
  std::printf("rigid hover without suction: <C_T> = %.3g, <C_z> = %.3g of a peak %.3f\n", mean, mean_lift,
              peak_lift);
  EXPECT_LT(std::abs(mean), 1e-3);
  // The strokes mirror each other: the second cycle's vertical force averages out too.
  EXPECT_GT(peak_lift, 0.1);
  EXPECT_LT(std::abs(mean_lift), 0.02 * peak_lift);
}

// With suction a plate moving normal to itself is pulled towards its leading edge in both strokes.
TEST(Uvlm3d, SuctionPullsAFlappingPlateForwardInBothStrokes) {
  const Hover hover;
  const SurfaceGrid planform = rectangle(5, 9, hover.semi_span);
  Uvlm fluid(planform.chord, planform.span, hover_options(true), MPI_COMM_WORLD);
  const int n = hover.steps_per_cycle;
  const std::vector<double> ct = hover_thrust(fluid, hover, planform, 2 * n);
  double down = 0, up = 0;
  for (int s = n; s < n + n / 2; ++s) down += ct[s] / (n / 2);
  for (int s = n + n / 2; s < 2 * n; ++s) up += ct[s] / (n / 2);
  std::printf("rigid hover with suction: <C_T> = %.4f in one stroke, %.4f in the other\n", down, up);
  EXPECT_GT(down, 1e-3);
  EXPECT_GT(up, 1e-3);
  EXPECT_NEAR(down / up, 1, 0.1);  // the strokes mirror each other
}

// The hover start: no free stream and the wing at rest at t = 0. The first step's shed ring has no
// circulation; every step's loads are finite and of the order of the stroke's, and the shed rings
// have width: the wake's first rows never coincide with the trailing edge.
TEST(Uvlm3d, HoverStartIsFreeOfSingularities) {
  Hover hover;
  hover.steps_per_cycle = 80;  // a finer step: the first rows are the closer
  const SurfaceGrid planform = rectangle(5, 9, hover.semi_span);
  Uvlm fluid(planform.chord, planform.span, hover_options(false), MPI_COMM_WORLD);
  const int span = planform.span;
  double largest = 0;
  for (int s = 0; s < hover.steps_per_cycle; ++s) {
    const double t = fluid.time() + hover.dt();
    const SurfaceGrid g = flapped(planform, hover.phi(t));
    const PanelLoads loads = fluid.solve(g, flapping_velocity(g, hover.phi_dot(t)), hover.dt());
    ASSERT_TRUE(loads.force.allFinite()) << "step " << s + 1;
    largest = std::max(largest, loads.total_force.norm() / (0.5 * hover.semi_span));
    fluid.advance();
    // The newest ring: between row 0 (the trailing edge) and row 1, away from the root (which stays put).
    double width = 0;
    for (int j = 1; j < span; ++j) {
      width = std::max(width, (fluid.wake_points().col(j) - fluid.wake_points().col(span + j)).norm());
    }
    EXPECT_GT(width, 1e-4) << "step " << s + 1;
    ASSERT_TRUE(fluid.wake_points().allFinite());
    ASSERT_TRUE(fluid.wake_circulation().allFinite());
  }
  std::printf("hover start: largest |C_F| over the first cycle %.3f\n", largest);
  EXPECT_LT(largest, 10);
  EXPECT_EQ(fluid.wake_rings(), hover.steps_per_cycle);
}

// A deforming root leaves the mirror plane by round-off or membrane strain: its chordwise segments and
// their images (of opposite sense) then lie a hair apart. They carry nothing under symmetry, so the
// wake's root corners move as the others do; with them, the corners there were flung by tens of chords
// in a step.
TEST(Uvlm3d, ARootJustOffTheMirrorPlaneFlingsNoWake) {
  Hover hover;
  SurfaceGrid planform = rectangle(5, 9, hover.semi_span);
  for (int i = 0; i < planform.chord; ++i) planform.points(1, i * planform.span) = 1e-4;
  UvlmOptions options = hover_options(false);
  options.convection_core = 0;  // the bound core alone: the floor would hide the pair
  Uvlm fluid(planform.chord, planform.span, options, MPI_COMM_WORLD);
  double farthest = 0;
  for (int s = 0; s < 2 * hover.steps_per_cycle; ++s) {
    const double t = fluid.time() + hover.dt();
    const SurfaceGrid g = flapped(planform, hover.phi(t));
    fluid.solve(g, flapping_velocity(g, hover.phi_dot(t)), hover.dt());
    fluid.advance();
    farthest = std::max(farthest, fluid.wake_points().colwise().norm().maxCoeff());
  }
  std::printf("root 1e-4 off the mirror: the farthest wake corner after 2 cycles at %.2f semi-spans\n",
              farthest / hover.semi_span);
  EXPECT_LT(farthest, 2.5 * hover.semi_span);  // 5.9 with the root segments and their images
}

// The largest change of C_z from one step to the next over steps [begin, end).
double largest_jump(const std::vector<double>& c, std::size_t begin, std::size_t end) {
  double jump = 0;
  for (std::size_t k = begin + 1; k < end; ++k) jump = std::max(jump, std::abs(c[k] - c[k - 1]));
  return jump;
}

// A truncated wake in hover, where it stays by the wing: rings dropped at full strength jolt the loads
// from step to step once truncation begins; faded out first, the loads stay as smooth as before it.
TEST(Uvlm3d, ATruncatedWakeFadesOutWithoutJoltingTheLoads) {
  Hover hover;
  hover.steps_per_cycle = 80;
  const SurfaceGrid planform = rectangle(5, 9, hover.semi_span);
  const int n = hover.steps_per_cycle;
  auto vertical_force = [&](int fade_rows) {
    UvlmOptions o = hover_options(false);
    o.wake_rows = n;
    o.wake_fade_rows = fade_rows;
    Uvlm fluid(planform.chord, planform.span, o, MPI_COMM_WORLD);
    std::vector<double> cz;
    hover_thrust(fluid, hover, planform, 3 * n, &cz);
    return cz;
  };
  const std::vector<double> abrupt = vertical_force(0), faded = vertical_force(n / 2);
  const double before = largest_jump(faded, n / 4, n);  // the first cycle, past the start
  std::printf(
      "truncation: largest step-to-step change of C_z %.3f before it, %.3f dropped at once, %.3f faded\n",
      before, largest_jump(abrupt, n, 3 * n), largest_jump(faded, n, 3 * n));
  EXPECT_GT(largest_jump(abrupt, n, 3 * n), 3 * before);
  EXPECT_LT(largest_jump(faded, n, 3 * n), 1.5 * before);
}

// Save after n steps, load into a fresh solver, continue: the bits of an uninterrupted run.
TEST(Uvlm3d, CheckpointResumesBitIdentically) {
  const Hover hover;
  const SurfaceGrid planform = ellipse(5, 9, hover.semi_span, 1.27);
  UvlmOptions options = hover_options(true);
  options.wake_rows = 30;  // the truncation too
  Uvlm straight(planform.chord, planform.span, options, MPI_COMM_WORLD);
  const std::vector<double> reference = hover_thrust(straight, hover, planform, 50);

  Uvlm first(planform.chord, planform.span, options, MPI_COMM_WORLD);
  std::vector<double> resumed = hover_thrust(first, hover, planform, 25);
  std::stringstream checkpoint;
  first.save(checkpoint);
  Uvlm second(planform.chord, planform.span, options, MPI_COMM_WORLD);
  second.load(checkpoint);
  const std::vector<double> rest = hover_thrust(second, hover, planform, 25);
  resumed.insert(resumed.end(), rest.begin(), rest.end());
  for (std::size_t s = 0; s < reference.size(); ++s) EXPECT_EQ(resumed[s], reference[s]) << "step " << s + 1;
  EXPECT_EQ(second.time(), straight.time());
  EXPECT_EQ(second.wake_rings(), 30);
  EXPECT_TRUE((second.wake_points().array() == straight.wake_points().array()).all());
  EXPECT_TRUE((second.bound_circulation().array() == straight.bound_circulation().array()).all());
}

TEST(Uvlm3d, CheckpointOfOtherOptionsOrOtherDataIsRefused) {
  Uvlm fluid(3, 3, UvlmOptions{}, MPI_COMM_WORLD);
  std::stringstream saved;
  fluid.save(saved);
  UvlmOptions other;
  other.leading_edge_suction = true;
  Uvlm different(3, 3, other, MPI_COMM_WORLD);
  try {
    different.load(saved);
    FAIL() << "loaded a checkpoint of other options";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "Uvlm::load: the checkpoint was written with other options");
  }
  std::stringstream garbage("not a checkpoint at all");
  try {
    fluid.load(garbage);
    FAIL() << "loaded garbage";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "Uvlm::load: not a uvlm3d checkpoint");
  }
  std::string truncated = saved.str();
  truncated.resize(truncated.size() - 4);
  std::stringstream cut(truncated);
  try {
    fluid.load(cut);
    FAIL() << "loaded a truncated checkpoint";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "Uvlm::load: the checkpoint is truncated");
  }
}

TEST(Uvlm3d, BadInputIsRefusedWithItsName) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  UvlmOptions bad;
  bad.wake_core = 0;
  EXPECT_EQ(message([&] { Uvlm(3, 3, bad, MPI_COMM_WORLD); }), "UvlmOptions: wake_core must be positive");
  UvlmOptions negative_floor;
  negative_floor.convection_core = -0.01;
  EXPECT_EQ(message([&] { Uvlm(3, 3, negative_floor, MPI_COMM_WORLD); }),
            "UvlmOptions: convection_core must not be negative");
  UvlmOptions fade_beyond;
  fade_beyond.wake_rows = 4;
  fade_beyond.wake_fade_rows = 5;
  EXPECT_EQ(message([&] { Uvlm(3, 3, fade_beyond, MPI_COMM_WORLD); }),
            "UvlmOptions: wake_fade_rows must be in [0, wake_rows]");
  EXPECT_EQ(message([&] { Uvlm(1, 3, UvlmOptions{}, MPI_COMM_WORLD); }),
            "UvlmOptions: the surface grid needs at least 2 x 2 points, got 1 x 3");
  Uvlm fluid(3, 3, UvlmOptions{}, MPI_COMM_WORLD);
  const SurfaceGrid wrong = rectangle(4, 3, 1);
  EXPECT_EQ(message([&] { fluid.solve(wrong, wrong, 0.1); }),
            "Uvlm::solve: the surface grid must have 3 x 3 points, got 4 x 3");
  const SurfaceGrid g = rectangle(3, 3, 1);
  EXPECT_EQ(message([&] { fluid.solve(g, g, 0); }), "Uvlm::solve: dt must be positive");
  SurfaceGrid collapsed = g;
  collapsed.at(1, 1) = collapsed.at(1, 0);
  collapsed.at(0, 1) = collapsed.at(0, 0);
  EXPECT_EQ(message([&] { fluid.solve(collapsed, g, 0.1); }),
            "uvlm: panel (0, 0) of the surface grid is degenerate (no area)");
  EXPECT_EQ(message([&] { fluid.advance(); }), "Uvlm::advance: no solve() to accept");
}

}  // namespace
