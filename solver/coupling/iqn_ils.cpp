#include "solver/coupling/iqn_ils.hpp"

#include <stdexcept>

#include "solver/coupling/impl/filtered_qr.hpp"
#include "solver/io/binary_io.hpp"

namespace fsidoe::coupling {
namespace {

// Prepends column `c` to `M` (newest first).
void prepend(Eigen::MatrixXd& M, const Eigen::VectorXd& c) {
  Eigen::MatrixXd grown(c.size(), M.cols() + 1);
  grown.col(0) = c;
  grown.rightCols(M.cols()) = M;
  M = std::move(grown);
}

}  // namespace

IqnIls::IqnIls(double omega0, int reuse, double filter_limit)
    : omega0_(omega0), reuse_(reuse), filter_limit_(filter_limit) {
  if (!(omega0 > 0 && omega0 <= 1)) throw std::invalid_argument("omega0 must be in (0, 1]");
  if (reuse < 0) throw std::invalid_argument("reuse must be ≥ 0");
  if (!(filter_limit > 0 && filter_limit < 1)) throw std::invalid_argument("filter limit must be in (0, 1)");
}

void IqnIls::initialize(Eigen::Index size) {
  size_ = size;
  iteration_ = 0;
  current_ = {Eigen::MatrixXd(size, 0), Eigen::MatrixXd(size, 0)};
  past_.clear();
}

Eigen::Index IqnIls::columns() const {
  Eigen::Index n = current_.V.cols();
  for (const auto& step : past_) n += step.V.cols();
  return n;
}

Eigen::VectorXd IqnIls::perform_acceleration(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde) {
  const Eigen::VectorXd residual = x_tilde - x;
  if (iteration_ > 0) {
    prepend(current_.V, residual - previous_residual_);
    prepend(current_.W, x_tilde - previous_x_tilde_);
  }
  previous_residual_ = residual;
  previous_x_tilde_ = x_tilde;
  ++iteration_;

  const Eigen::Index n = columns();
  if (n == 0) return x + omega0_ * residual;
  Eigen::MatrixXd V(size_, n), W(size_, n);
  Eigen::Index at = current_.V.cols();
  V.leftCols(at) = current_.V;
  W.leftCols(at) = current_.W;
  for (const auto& step : past_) {
    V.middleCols(at, step.V.cols()) = step.V;
    W.middleCols(at, step.W.cols()) = step.W;
    at += step.V.cols();
  }
  const impl::FilteredQr qr = impl::filtered_qr(V, filter_limit_);
  if (qr.kept.empty()) return x + omega0_ * residual;
  // c = −R⁻¹ Qᵀ r, then x ← x̃ + W c over the kept columns.
  const Eigen::VectorXd c = -qr.R.triangularView<Eigen::Upper>().solve(qr.Q.transpose() * residual);
  Eigen::VectorXd next = x_tilde;
  for (std::size_t i = 0; i < qr.kept.size(); ++i)
    next += c[static_cast<Eigen::Index>(i)] * W.col(qr.kept[i]);
  return next;
}

void IqnIls::iterations_converged() {
  if (reuse_ > 0 && current_.V.cols() > 0) {
    past_.push_front(std::move(current_));
    while (static_cast<int>(past_.size()) > reuse_) past_.pop_back();
  }
  current_ = {Eigen::MatrixXd(size_, 0), Eigen::MatrixXd(size_, 0)};
  iteration_ = 0;
}

void IqnIls::save(std::ostream& out) const {
  io::binary::write(out, static_cast<std::int64_t>(past_.size()));
  for (const auto& step : past_) {
    io::binary::write(out, step.V);
    io::binary::write(out, step.W);
  }
}

void IqnIls::load(std::istream& in) {
  std::int64_t steps;
  io::binary::read(in, steps);
  if (steps < 0 || steps > reuse_)
    throw std::runtime_error("iqn-ils checkpoint: wrong number of reused steps");
  past_.clear();
  for (std::int64_t i = 0; i < steps; ++i) {
    Differences d;
    io::binary::read(in, d.V);
    io::binary::read(in, d.W);
    if (d.V.rows() != size_ || d.W.rows() != size_ || d.V.cols() != d.W.cols())
      throw std::runtime_error("iqn-ils checkpoint: wrong interface size");
    past_.push_back(std::move(d));
  }
  current_ = {Eigen::MatrixXd(size_, 0), Eigen::MatrixXd(size_, 0)};
  iteration_ = 0;
}

}  // namespace fsidoe::coupling
