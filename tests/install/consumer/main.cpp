// Fits fsidoe's kriging (theta by maximum likelihood: dlib's optimizer inside the installed archive) on a
// 4 x 4 grid of a smooth function and prints its prediction at one point; exits 1 if it is not close.
#include <cmath>
#include <iostream>

#include "surrogates/kriging.hpp"

int main() {
  const auto f = [](double x, double y) { return x * x + 0.5 * y; };
  Eigen::MatrixXd X(16, 2);
  Eigen::VectorXd y(16);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      X.row(4 * i + j) << i / 3.0, j / 3.0;
      y(4 * i + j) = f(i / 3.0, j / 3.0);
    }
  fsidoe::surrogates::Kriging kriging;
  kriging.fit(X, y);
  Eigen::MatrixXd at(1, 2);
  at << 0.4, 0.7;
  const double mean = kriging.predict(at)(0);
  const double sd = std::sqrt(kriging.predict_variance(at)(0));
  std::cout << kriging.name() << " at (0.4, 0.7): " << mean << " +- " << sd << " (exact " << f(0.4, 0.7)
            << ")\n";
  return std::abs(mean - f(0.4, 0.7)) < 1e-2 ? 0 : 1;
}
