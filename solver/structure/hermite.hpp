// Element matrices of the Euler–Bernoulli beam with Hermite cubic shape functions (consistent mass)
// and of the linear axial bar. Element DOFs (w1, θ1, w2, θ2), or (u1, u2) for the bar.
#pragma once

#include <Eigen/Dense>

namespace fsidoe::structure::hermite {

using Matrix4 = Eigen::Matrix4d;
using Vector4 = Eigen::Vector4d;

// N(ξ) with ξ ∈ [0, 1] on an element of length `h`: w(ξ) = N(ξ)·(w1, θ1, w2, θ2).
Vector4 shape(double xi, double h);

Matrix4 bending_stiffness(double EI, double h);
Matrix4 consistent_mass(double m, double h);
// Consistent nodal load of a uniform transverse load q per length.
Vector4 uniform_load(double q, double h);

Eigen::Matrix2d bar_stiffness(double EA, double h);
Eigen::Matrix2d bar_mass(double m, double h);

}  // namespace fsidoe::structure::hermite
