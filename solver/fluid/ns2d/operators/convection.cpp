// Convection div(u u) on the staggered grid in conservative form (Harlow & Welch 1965). Through each face
// of a momentum cell the advecting velocity is the average of the two nearest faces of its own
// component; the transported velocity is either that average too (the second-order, energy-conserving
// central scheme of Morinishi, Lund, Vasilyev & Moin 1998) or Leonard's (1979) upwind-biased QUICK.
// Nonlinear, so a shell matrix: MatMult(N, u, y) gives y = N(u). Wall ghosts, two layers, come from
// StaggeredGrid::velocity_to_local. On a stretched grid the interpolations weigh by position (QUICK
// becomes the quadratic through its three points) and the fluxes' differences divide by the control
// volume's widths.
#include <exception>
#include <memory>

#include "solver/fluid/ns2d/operators/operators.hpp"

namespace fsidoe::ns2d {
namespace {

struct Convection {
  const StaggeredGrid* grid = nullptr;
  ConvectionScheme scheme = ConvectionScheme::central;
  OwnedVec local;  // ghosted copy of the velocity being convected
};

// Linear interpolation to x of q_a at a and q_b at b.
double linear(double x, double a, double q_a, double b, double q_b) {
  return q_a + (q_b - q_a) * (x - a) / (b - a);
}

// The quadratic through (a, q_a), (b, q_b), (c, q_c) at x (Lagrange).
double quadratic(double x, double a, double q_a, double b, double q_b, double c, double q_c) {
  return q_a * (x - b) * (x - c) / ((a - b) * (a - c)) + q_b * (x - a) * (x - c) / ((b - a) * (b - c)) +
         q_c * (x - a) * (x - b) / ((c - a) * (c - b));
}

// Four neighbouring values of the transported component along a line, at positions x, and the face
// between the middle two (x[1] < face < x[2]).
struct Stencil {
  double x[4], q[4];
};

// The transported value on the face, advected at a: the linear interpolation between the two nearest
// (central) or the quadratic through them and the next one upstream (QUICK; 3/4, 3/8, -1/8 on a
// uniform grid).
double transported(ConvectionScheme scheme, double a, const Stencil& s, double face) {
  if (scheme == ConvectionScheme::central) return linear(face, s.x[1], s.q[1], s.x[2], s.q[2]);
  return a > 0 ? quadratic(face, s.x[0], s.q[0], s.x[1], s.q[1], s.x[2], s.q[2])
               : quadratic(face, s.x[1], s.q[1], s.x[2], s.q[2], s.x[3], s.q[3]);
}

PetscErrorCode destroy_convection(void* context) {
  delete static_cast<Convection*>(context);
  return 0;
}

void apply(const Convection& n, Vec velocity, Vec result) {
  const StaggeredGrid& grid = *n.grid;
  DM dm = grid.velocity_dm();
  grid.velocity_to_local(velocity, n.local);
  DMDALocalInfo g;
  NS2D_CHECK(DMDAGetLocalInfo(dm, &g));
  const PetscScalar*** w = nullptr;
  PetscScalar*** y = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOFRead(dm, n.local, &w));
  NS2D_CHECK(DMDAVecGetArrayDOF(dm, result, &y));
  const ConvectionScheme s = n.scheme;
  // Component c of faces (i + k, j), k = -1..2, along x at their positions; likewise along y.
  const auto along_x = [&](int c, PetscInt i, PetscInt j) {
    Stencil st;
    for (int k = 0; k < 4; ++k) {
      st.x[k] = grid.face_x(c, i - 1 + k);
      st.q[k] = w[j][i - 1 + k][c];
    }
    return st;
  };
  const auto along_y = [&](int c, PetscInt i, PetscInt j) {
    Stencil st;
    for (int k = 0; k < 4; ++k) {
      st.x[k] = grid.face_y(c, j - 1 + k);
      st.q[k] = w[j - 1 + k][i][c];
    }
    return st;
  };
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j) {
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
      // x momentum on u(i, j), over the control volume [centre i, centre i + 1] x [south, north of
      // cell j]: fluxes through the cell centres east and west (advected by u, midway between two u
      // faces), the cell corners north and south (advected by v, interpolated along x).
      if (grid.is_pinned(0, i, j)) {
        y[j][i][0] = 0;
      } else {
        const double xe = grid.centre_x(i + 1), xw = grid.centre_x(i), xu = grid.east_x(i);
        const double ue = 0.5 * (w[j][i][0] + w[j][i + 1][0]), uw = 0.5 * (w[j][i - 1][0] + w[j][i][0]);
        const double vn = linear(xu, grid.centre_x(i), w[j][i][1], grid.centre_x(i + 1), w[j][i + 1][1]),
                     vs = linear(xu, grid.centre_x(i), w[j - 1][i][1], grid.centre_x(i + 1),
                                 w[j - 1][i + 1][1]);
        const double east = ue * transported(s, ue, along_x(0, i, j), xe);
        const double west = uw * transported(s, uw, along_x(0, i - 1, j), xw);
        const double north = vn * transported(s, vn, along_y(0, i, j), grid.north_y(j));
        const double south = vs * transported(s, vs, along_y(0, i, j - 1), grid.north_y(j - 1));
        y[j][i][0] = (east - west) / (xe - xw) + (north - south) / grid.dy(j);
      }
      // y momentum on v(i, j), likewise: fluxes through the cell corners east and west (advected by u,
      // interpolated along y), the cell centres north and south (advected by v).
      if (grid.is_pinned(1, i, j)) {
        y[j][i][1] = 0;
      } else {
        const double yn = grid.centre_y(j + 1), ys = grid.centre_y(j), yv = grid.north_y(j);
        const double ue = linear(yv, grid.centre_y(j), w[j][i][0], grid.centre_y(j + 1), w[j + 1][i][0]),
                     uw = linear(yv, grid.centre_y(j), w[j][i - 1][0], grid.centre_y(j + 1),
                                 w[j + 1][i - 1][0]);
        const double vn = 0.5 * (w[j][i][1] + w[j + 1][i][1]), vs = 0.5 * (w[j - 1][i][1] + w[j][i][1]);
        const double east = ue * transported(s, ue, along_x(1, i, j), grid.east_x(i));
        const double west = uw * transported(s, uw, along_x(1, i - 1, j), grid.east_x(i - 1));
        const double north = vn * transported(s, vn, along_y(1, i, j), yn);
        const double south = vs * transported(s, vs, along_y(1, i, j - 1), ys);
        y[j][i][1] = (east - west) / grid.dx(i) + (north - south) / (yn - ys);
      }
    }
  }
  NS2D_CHECK(DMDAVecRestoreArrayDOF(dm, result, &y));
  NS2D_CHECK(DMDAVecRestoreArrayDOFRead(dm, n.local, &w));
}

// PETSc calls this through the shell; an exception must not cross PETSc's C frames.
PetscErrorCode mult_convection(Mat N, Vec velocity, Vec result) {
  void* context = nullptr;
  PetscCall(MatShellGetContext(N, &context));
  try {
    apply(*static_cast<const Convection*>(context), velocity, result);
  } catch (const std::exception& e) {
    SETERRQ(PetscObjectComm(reinterpret_cast<PetscObject>(N)), PETSC_ERR_LIB, "%s", e.what());
  }
  return 0;
}

}  // namespace

OwnedMat create_convection(const StaggeredGrid& grid, ConvectionScheme scheme) {
  auto context = std::make_unique<Convection>();
  context->grid = &grid;
  context->scheme = scheme;
  NS2D_CHECK(DMCreateLocalVector(grid.velocity_dm(), context->local.out()));
  PetscInt local_size = 0, size = 0;
  {
    OwnedVec v;
    NS2D_CHECK(DMCreateGlobalVector(grid.velocity_dm(), v.out()));
    NS2D_CHECK(VecGetLocalSize(v, &local_size));
    NS2D_CHECK(VecGetSize(v, &size));
  }
  OwnedMat N;
  NS2D_CHECK(MatCreateShell(grid.comm(), local_size, local_size, size, size, context.get(), N.out()));
  NS2D_CHECK(MatShellSetContextDestroy(N, destroy_convection));
  context.release();  // the matrix owns it from here
  NS2D_CHECK(MatShellSetOperation(N, MATOP_MULT, reinterpret_cast<void (*)(void)>(mult_convection)));
  NS2D_CHECK(MatSetOptionsPrefix(N, "ns2d_N_"));
  NS2D_CHECK(MatViewFromOptions(N, nullptr, "-mat_view"));
  return N;
}

}  // namespace fsidoe::ns2d
