// The smallest MPI program for the cluster's smoke test: prints "rank R of N", so that the test sees
// whether srun --mpi=pmix wired the ranks into one MPI_COMM_WORLD.
#include <mpi.h>

#include <cstdio>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::printf("rank %d of %d\n", rank, size);
  MPI_Finalize();
  return 0;
}
