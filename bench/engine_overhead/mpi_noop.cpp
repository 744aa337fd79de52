// The smallest MPI program: what one `mpirun -np 1` start of an MPI solver costs before any work.
#include <mpi.h>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  MPI_Finalize();
  return 0;
}
