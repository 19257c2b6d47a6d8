#include "actionpool/perception/assignment.hpp"

#include <algorithm>
#include <limits>

namespace actionpool::perception {

namespace {

// Kuhn-Munkres with row/column potentials for rows <= cols (1-based internals).
std::vector<int> hungarian(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(static_cast<std::size_t>(n + 1)), v(static_cast<std::size_t>(m + 1));
  std::vector<int> p(static_cast<std::size_t>(m + 1)), way(static_cast<std::size_t>(m + 1));
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(static_cast<std::size_t>(m + 1), inf);
    std::vector<char> used(static_cast<std::size_t>(m + 1), 0);
    do {
      used[static_cast<std::size_t>(j0)] = 1;
      const int i0 = p[static_cast<std::size_t>(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        if (used[ju]) continue;
        const double cur = a(i0 - 1, j - 1) - u[static_cast<std::size_t>(i0)] - v[ju];
        if (cur < minv[ju]) {
          minv[ju] = cur;
          way[ju] = j0;
        }
        if (minv[ju] < delta) {
          delta = minv[ju];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        if (used[ju]) {
          u[static_cast<std::size_t>(p[ju])] += delta;
          v[ju] -= delta;
        } else {
          minv[ju] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<std::size_t>(j0)] != 0);
    do {
      const int j1 = way[static_cast<std::size_t>(j0)];
      p[static_cast<std::size_t>(j0)] = p[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0);
  }
  std::vector<int> row_to_col(static_cast<std::size_t>(n), -1);
  for (int j = 1; j <= m; ++j)
    if (p[static_cast<std::size_t>(j)] > 0) row_to_col[static_cast<std::size_t>(p[static_cast<std::size_t>(j)] - 1)] = j - 1;
  return row_to_col;
}

}  // namespace

std::vector<int> solve_assignment(const Eigen::MatrixXd& cost, double forbidden) {
  const auto rows = cost.rows(), cols = cost.cols();
  std::vector<int> result(static_cast<std::size_t>(rows), -1);
  if (rows == 0 || cols == 0) return result;
  // Forbidden pairs get a cost larger than any complete feasible assignment, so the solver uses
  // them only where nothing feasible is left; they are dropped afterwards.
  double feasible_sum = 0;
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j)
      if (cost(i, j) < forbidden) feasible_sum += std::abs(cost(i, j));
  const double big = 1 + 2 * feasible_sum + std::abs(forbidden);
  Eigen::MatrixXd a = cost;
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j)
      if (!(a(i, j) < forbidden)) a(i, j) = big;
  std::vector<int> assigned;
  if (rows <= cols) {
    assigned = hungarian(a);
    for (Eigen::Index i = 0; i < rows; ++i) result[static_cast<std::size_t>(i)] = assigned[static_cast<std::size_t>(i)];
  } else {
    assigned = hungarian(a.transpose());
    for (Eigen::Index j = 0; j < cols; ++j) {
      const int i = assigned[static_cast<std::size_t>(j)];
      if (i >= 0) result[static_cast<std::size_t>(i)] = static_cast<int>(j);
    }
  }
  for (Eigen::Index i = 0; i < rows; ++i) {
    const int j = result[static_cast<std::size_t>(i)];
    if (j >= 0 && !(cost(i, j) < forbidden)) result[static_cast<std::size_t>(i)] = -1;
  }
  return result;
}

}  // namespace actionpool::perception
