// Checkpoint and restore of the fractional-step solver: a restored run continues exactly where the
// checkpointed one went on, on the same ranks bit for bit, on one rank from a two-rank file to the solver
// tolerance; a checkpoint of another set-up is refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "fields.hpp"
#include "fluid/ns2d/fractional_step.hpp"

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

}  // namespace
}  // namespace fsidoe::ns2d
