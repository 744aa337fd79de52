// Checkpoint and restore of the fractional-step solver: a restored run continues exactly where the
// checkpointed one went on, on the same ranks bit for bit, on one rank from a two-rank file to the solver
// tolerance; a checkpoint of another set-up is refused. A step repeated from a saved state in memory (FSI
// sub-iterations) with the markers moved and moved back gives the first try's result bit for bit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "solver/fluid/ns2d/fractional_step.hpp"
#include "tests/unit/ns2d/fields.hpp"

namespace fsidoe::ns2d {
namespace {

// One file name for all ranks, removed at the end.
class Ns2dCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    long id = getpid();
    MPI_Bcast(&id, 1, MPI_LONG, 0, PETSC_COMM_WORLD);
    path_ = "/tmp/ns2d_checkpoint_test_" + std::to_string(id) + ".bin";
  }
  void TearDown() override {
    MPI_Barrier(PETSC_COMM_WORLD);
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (rank == 0) std::remove(path_.c_str());
  }
  std::string path_;
};

TEST_F(Ns2dCheckpoint, RestoredRunContinuesTheCheckpointedOne) {
  GridSpec s;
  s.nx = 24;
  s.ny = 20;
  s.walls.north_u = 1;
  const StaggeredGrid split(PETSC_COMM_WORLD, s), whole(PETSC_COMM_SELF, s);
  const double nu = 0.01, dt = 0.02;
  FractionalStep original(split, nu, dt, ConvectionScheme::quick);
  for (int k = 0; k < 8; ++k) original.step();
  original.checkpoint(path_);
  for (int k = 0; k < 6; ++k) original.step();

  FractionalStep same_ranks(split, nu, dt, ConvectionScheme::quick),
      one_rank(whole, nu, dt, ConvectionScheme::quick);
  same_ranks.restore(path_);
  one_rank.restore(path_);
  EXPECT_EQ(same_ranks.steps(), 8);
  for (int k = 0; k < 6; ++k) {
    same_ranks.step();
    one_rank.step();
  }
  EXPECT_EQ(testing::max_difference(split, original.velocity(), split, same_ranks.velocity(), true), 0.0);
  EXPECT_EQ(testing::max_difference(split, original.pressure(), split, same_ranks.pressure(), false), 0.0);
  const double across = testing::max_difference(split, original.velocity(), whole, one_rank.velocity(), true);
  NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD,
                         "restored on one rank from a two-rank checkpoint: velocity differs by %.2e\n",
                         across));
  EXPECT_LE(across, 1e-8);
}

TEST_F(Ns2dCheckpoint, RefusesAnotherSetUp) {
  GridSpec s;
  s.nx = s.ny = 16;
  s.periodic_x = s.periodic_y = true;
  const StaggeredGrid grid(PETSC_COMM_WORLD, s);
  FractionalStep(grid, 0.01, 0.02).checkpoint(path_);
  FractionalStep other_dt(grid, 0.01, 0.03);
  EXPECT_THROW(other_dt.restore(path_), std::runtime_error);
  GridSpec finer = s;
  finer.nx = 32;
  const StaggeredGrid other_grid(PETSC_COMM_WORLD, finer);
  FractionalStep on_other_grid(other_grid, 0.01, 0.02);
  EXPECT_THROW(on_other_grid.restore(path_), std::runtime_error);
}

// A plate of markers across the cavity at height y, one per grid spacing.
Markers plate(const StaggeredGrid& grid, double y) {
  Markers markers;
  for (double x = 0.3; x <= 0.7; x += grid.hx()) markers.push_back({x, y});
  return markers;
}

TEST(Ns2dRewind, RepeatedStepWithMovedMarkersReturnsToTheFirstTry) {
  GridSpec s;
  s.nx = s.ny = 24;
  s.walls.north_u = 1;
  const StaggeredGrid grid(PETSC_COMM_WORLD, s);
  FractionalStep solver(grid, 0.01, 0.02, ConvectionScheme::quick);
  for (int k = 0; k < 4; ++k) solver.step();
  FractionalStep::State start;
  solver.save(start);

  solver.set_immersed_boundary(plate(grid, 0.5), grid.hx());
  solver.step();
  OwnedVec first_try;
  NS2D_CHECK(VecDuplicate(solver.velocity(), first_try.out()));
  NS2D_CHECK(VecCopy(solver.velocity(), first_try));
  EXPECT_EQ(solver.steps(), 5);

  solver.rewind(start);
  EXPECT_EQ(solver.steps(), 4);
  solver.set_immersed_boundary(plate(grid, 0.45), grid.hx());
  solver.step();
  const double moved = testing::max_difference(grid, first_try, grid, solver.velocity(), true);
  EXPECT_GT(moved, 1e-3);  // the moved plate changes the step

  solver.rewind(start);
  solver.set_immersed_boundary(plate(grid, 0.5), grid.hx());
  solver.step();
  EXPECT_EQ(testing::max_difference(grid, first_try, grid, solver.velocity(), true), 0.0);
}

TEST(Ns2dRewind, RefusesAStateNeverSaved) {
  GridSpec s;
  s.nx = s.ny = 8;
  s.periodic_x = s.periodic_y = true;
  const StaggeredGrid grid(PETSC_COMM_WORLD, s);
  FractionalStep solver(grid, 0.01, 0.02);
  const FractionalStep::State never_saved;
  try {
    solver.rewind(never_saved);
    FAIL() << "rewind to an empty state";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "ns2d: rewind to a state that was never saved");
  }
}

}  // namespace
}  // namespace fsidoe::ns2d
