// Spreading of marker forces onto the staggered grid, the adjoint of the delta interpolation (Peskin
// 2002, Acta Numerica 11; Uhlmann 2005): H = E^T dV / (hx hy), so that sum(H F) hx hy = sum(F) dV and
// the total force on the fluid equals the force on the markers.
#include "solver/fluid/ns2d/operators/operators.hpp"

namespace fsidoe::ns2d {

OwnedMat create_spreading(const StaggeredGrid& grid, const Markers& markers, double volume) {
  const OwnedMat E = create_interpolation(grid, markers);
  OwnedMat H;
  NS2D_CHECK(MatTranspose(E, MAT_INITIAL_MATRIX, H.out()));
  NS2D_CHECK(MatScale(H, volume / (grid.hx() * grid.hy())));
  NS2D_CHECK(MatSetOptionsPrefix(H, "ns2d_H_"));
  NS2D_CHECK(MatViewFromOptions(H, nullptr, "-mat_view"));
  return H;
}

}  // namespace fsidoe::ns2d
