#include "solver/fluid/ns2d/petsc.hpp"

#include <stdexcept>
#include <string>

namespace fsidoe::ns2d {

void throw_petsc_error(PetscErrorCode code, const char* call, const char* file, int line) {
  const char* text = nullptr;
  // Without a message PETSc's code alone is still worth reporting: ignore this call's own failure.
  if (PetscErrorMessage(code, &text, nullptr) != 0 || text == nullptr) text = "unknown PETSc error";
  throw std::runtime_error(std::string("ns2d: ") + call + " failed (" + text + ", PETSc error " +
                           std::to_string(code) + ") at " + file + ":" + std::to_string(line));
}

}  // namespace fsidoe::ns2d
