#include "solver/coupling/impl/filtered_qr.hpp"

namespace fsidoe::coupling::impl {

FilteredQr filtered_qr(const Eigen::MatrixXd& V, double limit) {
  const Eigen::Index n = V.rows();
  Eigen::MatrixXd Q(n, std::min(n, V.cols()));
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(Q.cols(), Q.cols());
  std::vector<int> kept;
  for (Eigen::Index j = 0; j < V.cols() && static_cast<Eigen::Index>(kept.size()) < n; ++j) {
    const double norm = V.col(j).norm();
    if (norm == 0) continue;
    const Eigen::Index k = static_cast<Eigen::Index>(kept.size());
    Eigen::VectorXd v = V.col(j);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(k);
    // Twice is enough (Giraud et al., Numer. Math. 101, 2005).
    for (int pass = 0; pass < 2; ++pass)
      for (Eigen::Index i = 0; i < k; ++i) {
        const double projection = Q.col(i).dot(v);
        r[i] += projection;
        v -= projection * Q.col(i);
      }
    const double orthogonal = v.norm();
    if (orthogonal < limit * norm) continue;
    Q.col(k) = v / orthogonal;
    R.col(k).head(k) = r;
    R(k, k) = orthogonal;
    kept.push_back(static_cast<int>(j));
  }
  const Eigen::Index m = static_cast<Eigen::Index>(kept.size());
  return {Q.leftCols(m), R.topLeftCorner(m, m), kept};
}

}  // namespace fsidoe::coupling::impl
