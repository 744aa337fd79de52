// The discrete operators of the staggered grid, one function per operator and file, after PetIBM's
// src/operators (Chuang, Mesnard, Krishnan & Barba 2018). Each is a PETSc Mat between the grid's velocity
// (u, v) and pressure vectors, viewable through the options database under its own prefix, e.g.
// -ns2d_L_mat_view, -ns2d_G_mat_view ::ascii_info. Faces pinned on a wall have zero rows.
#pragma once

#include <array>
#include <vector>

#include "solver/fluid/ns2d/grid.hpp"

namespace fsidoe::ns2d {

// Pressure gradient G: pressure -> velocity, (p(i+1, j) - p(i, j)) / hx on u(i, j), likewise on v.
// Prefix ns2d_G_.
OwnedMat create_gradient(const StaggeredGrid& grid);

// Divergence D: velocity -> pressure, the net outflow of cell (i, j) over its area. The wall faces carry
// no flux; on a free stream the outlet's faces, pinned, carry theirs, the inlet's constant flux comes out
// in `inflow_terms` (a pressure vector created here): the divergence is D u + inflow_terms. On the
// unknowns D = -G^T (G has no rows on pinned faces), so D G stays the symmetric pressure Laplacian.
// Prefix ns2d_D_.
OwnedMat create_divergence(const StaggeredGrid& grid, OwnedVec& inflow_terms);

// Vector Laplacian L: velocity -> velocity, the 5-point stencil on each component. The walls' tangential
// velocities, which enter through the ghosts' reflection, and a free stream's inflow are not part of L:
// they come out in `wall_terms` (a velocity vector created here), so that the viscous term is
// L u + wall_terms. The outlet's velocity, a boundary value in the vector, is a column of L (rows next
// to the outlet only: L is symmetric on the unknowns). Prefix ns2d_L_.
OwnedMat create_laplacian(const StaggeredGrid& grid, OwnedVec& wall_terms);

// How convection interpolates the transported velocity to the faces of a momentum cell: the average of
// the two neighbours (second order, no numerical dissipation), or QUICK, the upwind-biased quadratic
// 3/4 q_up + 3/8 q_down - 1/8 q_upup of Leonard (1979, Comput. Methods Appl. Mech. Eng. 19), whose
// fourth-derivative dissipation damps the grid-scale wiggles of central differences at high cell
// Reynolds numbers. QUICK rather than the linear upwind 3/2 q_up - 1/2 q_upup: with Adams-Bashforth 2
// the latter's grid-scale mode (eigenvalue -4 u/h) limits the CFL number to 1/4, QUICK's (-u/(2h)) does not.
enum class ConvectionScheme { central, quick };

// Convection N(u) = div(u u) in conservative form: a shell matrix whose MatMult(N, u, y) evaluates the
// nonlinear N(u) into y; the grid must outlive it. Prefix ns2d_N_ (-ns2d_N_mat_view shows the shell).
OwnedMat create_convection(const StaggeredGrid& grid, ConvectionScheme scheme);

// The regularized delta kernel of the immersed boundary: the three-point function of Roma, Peskin &
// Berger (1999, J. Comput. Phys. 153), of r in grid spacings. Its shifts sum to one and have zero first
// moment, so that interpolation with it is exact on linear fields.
double roma_delta(double r);

// Lagrangian markers of an immersed boundary, (x, y) each; they must lie two cells or more inside any
// boundary (the kernel reaches 1.5 cells), anywhere in a periodic direction.
using Markers = std::vector<std::array<double, 2>>;

// Interpolation E: velocity -> marker velocities (u_0, v_0, u_1, v_1, ...), the faces' values weighted
// by delta(dx / hx) delta(dy / hy). Its rows are split over the ranks as PETSc decides, whatever the
// markers' positions. Prefix ns2d_E_.
OwnedMat create_interpolation(const StaggeredGrid& grid, const Markers& markers);

// Spreading H: marker forces -> force density on the faces, the adjoint of E for markers that each
// stand for a piece of the fluid of `volume` (Uhlmann 2005: the marker's boundary segment times the grid
// spacing; an area in 2D): H = E^T volume / (hx hy), so that the total force is kept,
// sum(H F) hx hy = sum(F) volume. Prefix ns2d_H_.
OwnedMat create_spreading(const StaggeredGrid& grid, const Markers& markers, double volume);

}  // namespace fsidoe::ns2d
