#include "solver/structure/hermite.hpp"

namespace fsidoe::structure::hermite {

Vector4 shape(double xi, double h) {
  const double x2 = xi * xi, x3 = x2 * xi;
  return {1.0 - 3.0 * x2 + 2.0 * x3, h * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, h * (x3 - x2)};
}

Matrix4 bending_stiffness(double EI, double h) {
  Matrix4 k;
  k << 12, 6 * h, -12, 6 * h,               //
      6 * h, 4 * h * h, -6 * h, 2 * h * h,  //
      -12, -6 * h, 12, -6 * h,              //
      6 * h, 2 * h * h, -6 * h, 4 * h * h;
  return EI / (h * h * h) * k;
}

Matrix4 consistent_mass(double m, double h) {
  Matrix4 k;
  k << 156, 22 * h, 54, -13 * h,              //
      22 * h, 4 * h * h, 13 * h, -3 * h * h,  //
      54, 13 * h, 156, -22 * h,               //
      -13 * h, -3 * h * h, -22 * h, 4 * h * h;
  return m * h / 420.0 * k;
}

Vector4 uniform_load(double q, double h) { return {q * h / 2, q * h * h / 12, q * h / 2, -q * h * h / 12}; }

Eigen::Matrix2d bar_stiffness(double EA, double h) {
  Eigen::Matrix2d k;
  k << 1, -1, -1, 1;
  return EA / h * k;
}

Eigen::Matrix2d bar_mass(double m, double h) {
  Eigen::Matrix2d k;
  k << 2, 1, 1, 2;
  return m * h / 6.0 * k;
}

}  // namespace fsidoe::structure::hermite
