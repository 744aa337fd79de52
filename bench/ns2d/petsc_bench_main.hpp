// The main of an ns2d bench: PETSc up (its options database holds the bench's -bench_/-cyl_ options),
// the bench, its error on stderr with exit 1, PETSc down.
#pragma once

#include <petscsys.h>

#include <cstdio>
#include <exception>

namespace fsidoe::ns2d::bench {

template <typename Bench>
int petsc_bench_main(int argc, char** argv, Bench bench) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 1;
  int status = 0;
  try {
    bench();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    status = 1;
  }
  return PetscFinalize() != 0 ? 1 : status;
}

}  // namespace fsidoe::ns2d::bench
