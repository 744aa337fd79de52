#include "surrogates/unit_box.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "surrogates/json_eigen.hpp"

namespace fsidoe::surrogates {

UnitBox::UnitBox(Eigen::VectorXd lower, Eigen::VectorXd upper)
    : lower_(std::move(lower)), upper_(std::move(upper)) {
  if (lower_.size() == 0) throw std::invalid_argument("UnitBox: no inputs");
  if (lower_.size() != upper_.size())
    throw std::invalid_argument("UnitBox: " + std::to_string(lower_.size()) + " lower bounds but " +
                                std::to_string(upper_.size()) + " upper bounds");
  for (Eigen::Index k = 0; k < lower_.size(); ++k) {
    if (!std::isfinite(lower_[k]) || !std::isfinite(upper_[k]))
      throw std::invalid_argument("UnitBox: the bounds of input " + std::to_string(k) + " are not finite");
    if (!(lower_[k] < upper_[k]))
      throw std::invalid_argument("UnitBox: input " + std::to_string(k) +
                                  " has an empty range (lower bound not below upper bound)");
  }
}

UnitBox UnitBox::bounding(const Eigen::MatrixXd& X) {
  if (X.rows() == 0 || X.cols() == 0) throw std::invalid_argument("UnitBox: no points to bound");
  const Eigen::VectorXd lo = X.colwise().minCoeff().transpose();
  const Eigen::VectorXd hi = X.colwise().maxCoeff().transpose();
  for (Eigen::Index k = 0; k < X.cols(); ++k)
    if (lo[k] == hi[k])
      throw std::invalid_argument("UnitBox: input " + std::to_string(k) +
                                  " is constant over the points; give the box explicitly or drop the input");
  return UnitBox(lo, hi);
}

Eigen::MatrixXd UnitBox::to_unit(const Eigen::MatrixXd& X) const {
  if (X.cols() != dim())
    throw std::invalid_argument("UnitBox: points have " + std::to_string(X.cols()) + " inputs, the box has " +
                                std::to_string(dim()));
  const Eigen::RowVectorXd inv_width = (upper_ - lower_).cwiseInverse().transpose();
  return (X.rowwise() - lower_.transpose()).array().rowwise() * inv_width.array();
}

Eigen::MatrixXd UnitBox::from_unit(const Eigen::MatrixXd& U) const {
  if (U.cols() != dim())
    throw std::invalid_argument("UnitBox: points have " + std::to_string(U.cols()) + " inputs, the box has " +
                                std::to_string(dim()));
  const Eigen::RowVectorXd width = (upper_ - lower_).transpose();
  return (U.array().rowwise() * width.array()).matrix().rowwise() + lower_.transpose();
}

nlohmann::json UnitBox::to_json() const {
  return {{"lower", detail::vector_to_json(lower_)}, {"upper", detail::vector_to_json(upper_)}};
}

UnitBox UnitBox::from_json(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("lower") || !j.contains("upper"))
    throw std::invalid_argument("UnitBox: expected an object with \"lower\" and \"upper\"");
  return UnitBox(detail::vector_from_json(j.at("lower"), "UnitBox lower"),
                 detail::vector_from_json(j.at("upper"), "UnitBox upper"));
}

}  // namespace fsidoe::surrogates
