// The beam seen at a set of material points (the fluid's nodes on the elastic part): displacements and
// velocities by the element interpolation, and nodal forces back to a consistent load vector by its
// transpose, so that the transfer conserves the virtual work: Fᵀ δd = fᵀ δq.
#pragma once

#include <vector>

#include "solver/structure/structural_model.hpp"

namespace fsidoe::structure {

class InterfaceMap {
 public:
  // `points`: reference abscissae in [x_root, x_root + L]. `model` must outlive the map.
  InterfaceMap(const StructuralModel& model, std::vector<double> points);

  int points() const { return static_cast<int>(points_.size()); }
  // Stacked (x, y) per point: [dx0, dy0, dx1, dy1, ...].
  Eigen::VectorXd displacements(const Eigen::VectorXd& q) const;
  Eigen::VectorXd velocities(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;
  // Load vector of the point forces `forces` (stacked like displacements) in configuration q.
  Eigen::VectorXd load(const Eigen::VectorXd& q, const Eigen::VectorXd& forces) const;

 private:
  const StructuralModel& model_;
  std::vector<double> points_;
  // For a linear model the map is one constant matrix, assembled once (the hot path of the coupling).
  SparseMatrix linear_map_;
};

}  // namespace fsidoe::structure
