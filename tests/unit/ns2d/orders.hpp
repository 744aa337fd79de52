// Observed orders of convergence over successive grid refinements, for the ns2d operator tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "solver/fluid/ns2d/petsc.hpp"

namespace fsidoe::ns2d::testing {

// y = A x in a new vector of `range`.
inline OwnedVec apply(Mat A, Vec x, DM range) {
  OwnedVec y;
  NS2D_CHECK(DMCreateGlobalVector(range, y.out()));
  NS2D_CHECK(MatMult(A, x, y));
  return y;
}

// The orders between successive errors (each grid twice as fine), printed, each expected >= `at_least`.
inline void expect_order(const std::vector<double>& errors, double at_least, const char* what) {
  for (size_t k = 1; k < errors.size(); ++k) {
    const double order = std::log2(errors[k - 1] / errors[k]);
    NS2D_CHECK(PetscPrintf(PETSC_COMM_WORLD, "%s: error %.3e -> %.3e, order %.2f\n", what, errors[k - 1],
                           errors[k], order));
    EXPECT_GE(order, at_least) << what;
  }
}

}  // namespace fsidoe::ns2d::testing
