// Thin QR factorization V = Q R by modified Gram–Schmidt with one re-orthogonalization, dropping
// columns that are nearly dependent on the ones before them (‖v_⊥‖ < limit · ‖v‖: the QR2 filter of
// Haelterman et al., Comput. Struct. 171, 2016). Columns are taken in order, so put the newest first.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace fsidoe::coupling::impl {

struct FilteredQr {
  Eigen::MatrixXd Q;      // orthonormal columns
  Eigen::MatrixXd R;      // upper triangular, kept × kept
  std::vector<int> kept;  // indices of the columns of V that were kept, in order
};

FilteredQr filtered_qr(const Eigen::MatrixXd& V, double limit);

}  // namespace fsidoe::coupling::impl
