// Three-point regularized delta function of Roma, Peskin & Berger (1999, J. Comput. Phys. 153, 509-534),
// the kernel of direct-forcing immersed boundaries on staggered grids (Uhlmann 2005).
#include <cmath>

#include "solver/fluid/ns2d/operators/operators.hpp"

namespace fsidoe::ns2d {

double roma_delta(double r) {
  const double a = std::abs(r);
  if (a <= 0.5) return (1 + std::sqrt(1 - 3 * a * a)) / 3;
  if (a <= 1.5) return (5 - 3 * a - std::sqrt(1 - 3 * (1 - a) * (1 - a))) / 6;
  return 0;
}

}  // namespace fsidoe::ns2d
