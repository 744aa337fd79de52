// Internal: the split between kriging.cpp (Eigen) and kriging_mle.cpp (the Dlib optimizer, kept in its
// own translation unit because Dlib is slow to compile).
#pragma once

#include <Eigen/Core>

#include "surrogates/kriging.hpp"

namespace fsidoe::surrogates::detail {

/// theta maximizing the likelihood (Kriging::negative_log_likelihood) inside the options' box.
Eigen::VectorXd maximize_kriging_likelihood(const Eigen::MatrixXd& U, const Eigen::VectorXd& z,
                                            const KrigingOptions& options);

}  // namespace fsidoe::surrogates::detail
