// PETSc glue for ns2d: every PETSc call goes through NS2D_CHECK, which turns a nonzero error code into
// an exception naming the call and its place, and every PETSc object is held by an Owned handle, so that
// an exception thrown half-way through a set-up leaks nothing.
#pragma once

#include <petscdmda.h>
#include <petscksp.h>

#include <utility>

namespace fsidoe::ns2d {

[[noreturn]] void throw_petsc_error(PetscErrorCode code, const char* call, const char* file, int line);

inline void check(PetscErrorCode code, const char* call, const char* file, int line) {
  if (code != 0) throw_petsc_error(code, call, file, line);
}

#define NS2D_CHECK(call) ::fsidoe::ns2d::check((call), #call, __FILE__, __LINE__)

// Sole owner of one PETSc object; Destroy is the object's XxxDestroy.
template <typename T, PetscErrorCode (*Destroy)(T*)>
class Owned {
 public:
  Owned() = default;
  Owned(Owned&& other) noexcept : object_(std::exchange(other.object_, nullptr)) {}
  Owned& operator=(Owned&& other) noexcept {
    if (this != &other) {
      reset();
      object_ = std::exchange(other.object_, nullptr);
    }
    return *this;
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  ~Owned() { reset(); }

  operator T() const { return object_; }
  // For PETSc's create functions, which write the new object through a pointer.
  T* out() {
    reset();
    return &object_;
  }

 private:
  // A destructor cannot throw: a failing XxxDestroy has already printed PETSc's traceback.
  void reset() {
    if (object_ != nullptr) Destroy(&object_);
    object_ = nullptr;
  }
  T object_ = nullptr;
};

using OwnedDM = Owned<DM, DMDestroy>;
using OwnedVec = Owned<Vec, VecDestroy>;
using OwnedMat = Owned<Mat, MatDestroy>;
using OwnedKSP = Owned<KSP, KSPDestroy>;
using OwnedNullSpace = Owned<MatNullSpace, MatNullSpaceDestroy>;
using OwnedViewer = Owned<PetscViewer, PetscViewerDestroy>;

}  // namespace fsidoe::ns2d
