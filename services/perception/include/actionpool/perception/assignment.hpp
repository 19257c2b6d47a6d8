#pragma once
// Minimum-cost assignment of rows to columns (Hungarian / Kuhn-Munkres with potentials, O(n^3)),
// for data association. Rectangular costs are fine; entries >= `forbidden` (outside the gate)
// are never assigned.
#include <vector>

#include <Eigen/Core>

namespace actionpool::perception {

// result[row] = assigned column, or -1.
std::vector<int> solve_assignment(const Eigen::MatrixXd& cost, double forbidden);

}  // namespace actionpool::perception
