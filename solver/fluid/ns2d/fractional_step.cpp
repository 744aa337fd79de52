#include "solver/fluid/ns2d/fractional_step.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "solver/fluid/ns2d/operators/assembly.hpp"

namespace fsidoe::ns2d {
namespace {

// Passes of the direct forcing a step. On the cylinder test (64^2, markers one h apart) the markers'
// slip after the projection is 15 % of the stream with one pass, 2 % with three, no less with five.
constexpr int kForcingPasses = 3;

// The volumes of the velocity faces (products of the mean distances to their neighbours in x and y; 1 on
// the pinned ones) and the areas of the cells: on a stretched grid V_u L and V_p D G are the symmetric
// forms of the viscous and pressure operators.
double face_volume(const StaggeredGrid& grid, int c, int i, int j) {
  return 0.25 * (grid.face_x(c, i + 1) - grid.face_x(c, i - 1)) *
         (grid.face_y(c, j + 1) - grid.face_y(c, j - 1));
}

void control_volumes(const StaggeredGrid& grid, OwnedVec& faces, OwnedVec& cells) {
  NS2D_CHECK(DMCreateGlobalVector(grid.velocity_dm(), faces.out()));
  NS2D_CHECK(DMCreateGlobalVector(grid.pressure_dm(), cells.out()));
  const DMDALocalInfo g = grid.owned();
  PetscScalar*** f = nullptr;
  PetscScalar** a = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOF(grid.velocity_dm(), faces, &f));
  NS2D_CHECK(DMDAVecGetArray(grid.pressure_dm(), cells, &a));
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j) {
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
      a[j][i] = grid.dx(i) * grid.dy(j);
      for (int c = 0; c < 2; ++c) f[j][i][c] = grid.is_pinned(c, i, j) ? 1 : face_volume(grid, c, i, j);
    }
  }
  NS2D_CHECK(DMDAVecRestoreArray(grid.pressure_dm(), cells, &a));
  NS2D_CHECK(DMDAVecRestoreArrayDOF(grid.velocity_dm(), faces, &f));
}

}  // namespace

FractionalStep::FractionalStep(const StaggeredGrid& grid, double viscosity, double dt,
                               ConvectionScheme convection)
    : grid_(grid), viscosity_(viscosity), dt_(dt) {
  if (!(viscosity > 0) || !(dt > 0)) throw std::invalid_argument("ns2d: viscosity and dt must be positive");
  gradient_ = create_gradient(grid);
  divergence_ = create_divergence(grid, inflow_terms_);
  laplacian_ = create_laplacian(grid, wall_terms_);
  convection_ = create_convection(grid, convection);

  control_volumes(grid, face_volumes_, cell_areas_);
  NS2D_CHECK(MatMatMult(divergence_, gradient_, MAT_INITIAL_MATRIX, PETSC_DEFAULT, poisson_.out()));
  // Symmetric on a stretched grid only so; a uniform grid keeps D G itself.
  if (grid.stretched()) NS2D_CHECK(MatDiagonalScale(poisson_, cell_areas_, nullptr));
  NS2D_CHECK(MatSetOptionsPrefix(poisson_, "ns2d_P_"));
  NS2D_CHECK(MatNullSpaceCreate(grid.comm(), PETSC_TRUE, 0, nullptr, constants_.out()));
  NS2D_CHECK(MatSetNullSpace(poisson_, constants_));
  NS2D_CHECK(MatViewFromOptions(poisson_, nullptr, "-mat_view"));

  NS2D_CHECK(MatDuplicate(laplacian_, MAT_COPY_VALUES, momentum_.out()));
  NS2D_CHECK(MatScale(momentum_, -0.5 * viscosity));
  NS2D_CHECK(MatShift(momentum_, 1 / dt));
  if (grid.stretched()) NS2D_CHECK(MatDiagonalScale(momentum_, face_volumes_, nullptr));
  if (grid.spec().free_stream) {
    // The outlet's velocity is known before the solve (convective condition): its columns go to the
    // right-hand side, so that the momentum matrix stays symmetric for CG.
    const DMDALocalInfo g = grid.owned();
    std::vector<PetscInt> outlet;
    if (g.xs + g.xm == g.mx)
      for (PetscInt j = g.ys; j < g.ys + g.ym; ++j) outlet.push_back(detail::local_index(g, g.mx - 1, j, 0));
    NS2D_CHECK(MatZeroRowsColumnsLocal(momentum_, static_cast<PetscInt>(outlet.size()), outlet.data(), 1 / dt,
                                       nullptr, nullptr));
  }
  NS2D_CHECK(MatSetOptionsPrefix(momentum_, "ns2d_velocity_"));
  NS2D_CHECK(MatViewFromOptions(momentum_, nullptr, "-mat_view"));

  for (OwnedVec* v : {&velocity_, &convected_, &convected_before_, &rhs_, &scratch_, &outlet_})
    NS2D_CHECK(DMCreateGlobalVector(grid.velocity_dm(), v->out()));
  NS2D_CHECK(DMCreateLocalVector(grid.velocity_dm(), local_.out()));
  for (OwnedVec* v : {&pressure_, &increment_, &poisson_rhs_})
    NS2D_CHECK(DMCreateGlobalVector(grid.pressure_dm(), v->out()));
  NS2D_CHECK(VecSet(velocity_, 0));
  NS2D_CHECK(VecSet(outlet_, 0));
  // A free stream starts uniform, outlet included: the impulsive start of a body placed in it.
  if (grid.spec().free_stream) NS2D_CHECK(VecStrideSet(velocity_, 0, grid.spec().free_stream_u));
  NS2D_CHECK(VecSet(pressure_, 0));
  NS2D_CHECK(VecSet(increment_, 0));

  PC pc = nullptr;
  NS2D_CHECK(KSPCreate(grid.comm(), velocity_ksp_.out()));
  NS2D_CHECK(KSPSetOptionsPrefix(velocity_ksp_, "ns2d_velocity_"));
  NS2D_CHECK(KSPSetOperators(velocity_ksp_, momentum_, momentum_));
  NS2D_CHECK(KSPSetType(velocity_ksp_, KSPCG));
  NS2D_CHECK(KSPGetPC(velocity_ksp_, &pc));
  NS2D_CHECK(PCSetType(pc, PCJACOBI));
  NS2D_CHECK(KSPSetTolerances(velocity_ksp_, 1e-10, 1e-14, PETSC_DEFAULT, PETSC_DEFAULT));
  // u^n is a good first guess of u*.
  NS2D_CHECK(KSPSetInitialGuessNonzero(velocity_ksp_, PETSC_TRUE));
  NS2D_CHECK(KSPSetFromOptions(velocity_ksp_));

  NS2D_CHECK(KSPCreate(grid.comm(), poisson_ksp_.out()));
  NS2D_CHECK(KSPSetOptionsPrefix(poisson_ksp_, "ns2d_"));
  NS2D_CHECK(KSPSetOperators(poisson_ksp_, poisson_, poisson_));
  // GMRES + BoomerAMG by default, the fastest measured (bench/ns2d, 512 x 256: 0.27 s a step against
  // 124 s with the reference study's GMRES + Jacobi, one option away: -ns2d_pc_type jacobi). GMRES, not
  // CG: D G is negative semi-definite. PCGAMG where PETSc was built without hypre.
  NS2D_CHECK(KSPSetType(poisson_ksp_, KSPGMRES));
  NS2D_CHECK(KSPGetPC(poisson_ksp_, &pc));
  PetscBool hypre = PETSC_FALSE;
  NS2D_CHECK(PetscHasExternalPackage("hypre", &hypre));
  NS2D_CHECK(PCSetType(pc, hypre ? PCHYPRE : PCGAMG));
  // GMRES + Jacobi takes some 24000 iterations a step at 512 x 256 cells: PETSc's default cap of 10000
  // would stop it short.
  NS2D_CHECK(KSPSetTolerances(poisson_ksp_, 1e-8, 1e-14, PETSC_DEFAULT, 100000));
  NS2D_CHECK(KSPSetFromOptions(poisson_ksp_));
}

void FractionalStep::step() {
  // Explicit convection: AB2 from the second step on.
  NS2D_CHECK(MatMult(convection_, velocity_, convected_));
  NS2D_CHECK(VecCopy(convected_, scratch_));
  if (steps_ > 0) NS2D_CHECK(VecAXPBY(scratch_, -0.5, 1.5, convected_before_));
  std::swap(convected_, convected_before_);

  // rhs = u^n/dt + nu/2 L u^n + nu b_wall - convection - G p^(n-1/2)
  NS2D_CHECK(MatMult(laplacian_, velocity_, rhs_));
  NS2D_CHECK(VecAXPBY(rhs_, 1 / dt_, 0.5 * viscosity_, velocity_));
  NS2D_CHECK(VecAXPBYPCZ(rhs_, viscosity_, -1, 1, wall_terms_, scratch_));
  NS2D_CHECK(MatMult(gradient_, pressure_, scratch_));
  NS2D_CHECK(VecAXPY(rhs_, -1, scratch_));
  if (grid_.spec().free_stream) {
    advance_outlet();
    // Crank-Nicolson's new half of the outlet's column of L; the outlet rows hold u^(n+1) there.
    NS2D_CHECK(MatMult(laplacian_, outlet_, scratch_));
    NS2D_CHECK(VecAXPY(rhs_, 0.5 * viscosity_, scratch_));
  }
  if (grid_.stretched()) NS2D_CHECK(VecPointwiseMult(rhs_, rhs_, face_volumes_));
  if (grid_.spec().free_stream) set_outlet(rhs_, 1 / dt_);
  NS2D_CHECK(KSPSolve(velocity_ksp_, rhs_, velocity_));
  KSPConvergedReason reason;
  NS2D_CHECK(KSPGetConvergedReason(velocity_ksp_, &reason));
  if (reason < 0)
    throw std::runtime_error("ns2d: the momentum solve diverged (reason " + std::to_string(reason) + ")");
  // The solve gives the outlet only to its tolerance: exact values, so that the mass balance is exact.
  if (grid_.spec().free_stream) set_outlet(velocity_, 1);

  if (interpolation_ != nullptr) {
    // Multi-direct forcing (Luo, Wang, Wang & Lin 2007; Breugem 2012): the markers' kernels overlap, so
    // one pass leaves slip; each pass forces what is left of it, and the forces add up.
    NS2D_CHECK(VecSet(marker_force_, 0));
    for (int pass = 0; pass < kForcingPasses; ++pass) {
      NS2D_CHECK(MatMult(interpolation_, velocity_, marker_slip_));
      NS2D_CHECK(VecAYPX(marker_slip_, -1, marker_velocity_));
      NS2D_CHECK(VecAXPY(marker_force_, 1 / dt_, marker_slip_));
      NS2D_CHECK(MatMult(spreading_, marker_slip_, scratch_));
      NS2D_CHECK(VecAXPY(velocity_, 1, scratch_));
    }
  }

  // Projection of u* on the divergence-free fields.
  divergence(velocity_, poisson_rhs_);
  NS2D_CHECK(VecScale(poisson_rhs_, 1 / dt_));
  if (grid_.stretched()) NS2D_CHECK(VecPointwiseMult(poisson_rhs_, poisson_rhs_, cell_areas_));
  NS2D_CHECK(MatNullSpaceRemove(constants_, poisson_rhs_));
  const double start = MPI_Wtime();
  NS2D_CHECK(KSPSolve(poisson_ksp_, poisson_rhs_, increment_));
  poisson_seconds_total_ += MPI_Wtime() - start;
  poisson_iterations_total_ += poisson_iterations();
  NS2D_CHECK(KSPGetConvergedReason(poisson_ksp_, &reason));
  if (reason < 0)
    throw std::runtime_error("ns2d: the pressure solve diverged (reason " + std::to_string(reason) + ")");
  NS2D_CHECK(MatMult(gradient_, increment_, scratch_));
  NS2D_CHECK(VecAXPY(velocity_, -dt_, scratch_));
  NS2D_CHECK(VecAXPY(pressure_, 1, increment_));
  ++steps_;
}

void FractionalStep::divergence(Vec velocity, Vec result) const {
  NS2D_CHECK(MatMult(divergence_, velocity, result));
  NS2D_CHECK(VecAXPY(result, 1, inflow_terms_));
}

void FractionalStep::advance_outlet() {
  // Orlanski's (1976) convective condition du/dt + U du/dx = 0 at the outlet face, explicit and upwind
  // (PetIBM's), then one uniform shift so that the outflow equals the inflow: the Poisson problem with
  // its Neumann boundaries is then exactly compatible.
  const GridSpec& s = grid_.spec();
  const double courant = s.free_stream_u * dt_ / grid_.dx(s.nx - 1);
  grid_.velocity_to_local(velocity_, local_);
  const DMDALocalInfo g = grid_.owned();
  const PetscScalar*** w = nullptr;
  PetscScalar*** b = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOFRead(grid_.velocity_dm(), local_, &w));
  NS2D_CHECK(DMDAVecGetArrayDOF(grid_.velocity_dm(), outlet_, &b));
  double flux = 0;
  if (g.xs + g.xm == g.mx) {
    const PetscInt i = g.mx - 1;
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j) {
      b[j][i][0] = w[j][i][0] - courant * (w[j][i][0] - w[j][i - 1][0]);
      flux += b[j][i][0] * grid_.dy(j);
    }
  }
  double total = 0;
  MPI_Allreduce(&flux, &total, 1, MPI_DOUBLE, MPI_SUM, grid_.comm());
  const double shift = s.free_stream_u - total / s.ly;
  if (g.xs + g.xm == g.mx)
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j) b[j][g.mx - 1][0] += shift;
  NS2D_CHECK(DMDAVecRestoreArrayDOF(grid_.velocity_dm(), outlet_, &b));
  NS2D_CHECK(DMDAVecRestoreArrayDOFRead(grid_.velocity_dm(), local_, &w));
}

void FractionalStep::set_outlet(Vec v, double scale) const {
  const DMDALocalInfo g = grid_.owned();
  if (g.xs + g.xm != g.mx) return;
  const PetscScalar*** b = nullptr;
  PetscScalar*** a = nullptr;
  NS2D_CHECK(DMDAVecGetArrayDOFRead(grid_.velocity_dm(), outlet_, &b));
  NS2D_CHECK(DMDAVecGetArrayDOF(grid_.velocity_dm(), v, &a));
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j) a[j][g.mx - 1][0] = scale * b[j][g.mx - 1][0];
  NS2D_CHECK(DMDAVecRestoreArrayDOF(grid_.velocity_dm(), v, &a));
  NS2D_CHECK(DMDAVecRestoreArrayDOFRead(grid_.velocity_dm(), outlet_, &b));
}

void FractionalStep::set_immersed_boundary(const Markers& markers, double segment) {
  marker_volume_ = segment * std::sqrt(grid_.hx() * grid_.hy());
  interpolation_ = create_interpolation(grid_, markers);
  spreading_ = create_spreading(grid_, markers, marker_volume_);
  NS2D_CHECK(MatCreateVecs(interpolation_, nullptr, marker_velocity_.out()));
  NS2D_CHECK(VecDuplicate(marker_velocity_, marker_force_.out()));
  NS2D_CHECK(VecDuplicate(marker_velocity_, marker_slip_.out()));
  NS2D_CHECK(VecSet(marker_velocity_, 0));
  NS2D_CHECK(VecSet(marker_force_, 0));
}

void FractionalStep::save(State& state) const {
  const std::pair<Vec, OwnedVec*> copies[] = {{velocity_, &state.velocity},
                                              {pressure_, &state.pressure},
                                              {convected_before_, &state.convected_before}};
  for (const auto& [from, to] : copies) {
    if (*to == nullptr) NS2D_CHECK(VecDuplicate(from, to->out()));
    NS2D_CHECK(VecCopy(from, *to));
  }
  state.steps = steps_;
}

void FractionalStep::rewind(const State& state) {
  if (state.velocity == nullptr) throw std::logic_error("ns2d: rewind to a state that was never saved");
  NS2D_CHECK(VecCopy(state.velocity, velocity_));
  NS2D_CHECK(VecCopy(state.pressure, pressure_));
  NS2D_CHECK(VecCopy(state.convected_before, convected_before_));
  steps_ = state.steps;
}

namespace {

// First entry of a checkpoint: refuses files that are not ns2d checkpoints.
constexpr PetscInt kCheckpointTag = 0x6e733264;  // "ns2d"

}  // namespace

void FractionalStep::checkpoint(const std::string& path) const {
  OwnedViewer file;
  NS2D_CHECK(PetscViewerBinaryOpen(grid_.comm(), path.c_str(), FILE_MODE_WRITE, file.out()));
  // No .info file of viewer options beside the checkpoint.
  NS2D_CHECK(PetscViewerBinarySetSkipInfo(file, PETSC_TRUE));
  const PetscInt header[4] = {kCheckpointTag, grid_.spec().nx, grid_.spec().ny, steps_};
  const PetscReal parameters[2] = {viscosity_, dt_};
  NS2D_CHECK(PetscViewerBinaryWrite(file, header, 4, PETSC_INT));
  NS2D_CHECK(PetscViewerBinaryWrite(file, parameters, 2, PETSC_REAL));
  for (Vec v :
       {static_cast<Vec>(velocity_), static_cast<Vec>(pressure_), static_cast<Vec>(convected_before_)})
    NS2D_CHECK(VecView(v, file));
}

void FractionalStep::restore(const std::string& path) {
  OwnedViewer file;
  NS2D_CHECK(PetscViewerBinaryOpen(grid_.comm(), path.c_str(), FILE_MODE_READ, file.out()));
  PetscInt header[4] = {0, 0, 0, 0};
  PetscReal parameters[2] = {0, 0};
  NS2D_CHECK(PetscViewerBinaryRead(file, header, 4, nullptr, PETSC_INT));
  NS2D_CHECK(PetscViewerBinaryRead(file, parameters, 2, nullptr, PETSC_REAL));
  if (header[0] != kCheckpointTag || header[1] != grid_.spec().nx || header[2] != grid_.spec().ny ||
      parameters[0] != viscosity_ || parameters[1] != dt_)
    throw std::runtime_error("ns2d: " + path + " is not a checkpoint of this grid, viscosity and dt");
  for (Vec v :
       {static_cast<Vec>(velocity_), static_cast<Vec>(pressure_), static_cast<Vec>(convected_before_)})
    NS2D_CHECK(VecLoad(v, file));
  steps_ = static_cast<int>(header[3]);
}

PetscInt FractionalStep::poisson_iterations() const {
  PetscInt iterations = 0;
  NS2D_CHECK(KSPGetIterationNumber(poisson_ksp_, &iterations));
  return iterations;
}

}  // namespace fsidoe::ns2d
