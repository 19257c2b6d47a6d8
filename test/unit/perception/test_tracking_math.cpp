// The estimation pieces of the human detector: Hungarian assignment and the constant-velocity
// Kalman filter.
#include <doctest/doctest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include <Eigen/Dense>

#include "actionpool/perception/assignment.hpp"
#include "actionpool/perception/kalman_filter.hpp"

using namespace actionpool::perception;

namespace {
// Exhaustive minimum over all injections rows -> cols (rows <= cols), respecting the gate.
double brute_force(const Eigen::MatrixXd& c, double forbidden, int* count) {
  std::vector<int> cols(static_cast<std::size_t>(c.cols()));
  std::iota(cols.begin(), cols.end(), 0);
  double best = 1e18;
  int best_n = -1;
  do {
    double sum = 0;
    int n = 0;
    for (Eigen::Index i = 0; i < c.rows(); ++i) {
      const double v = c(i, cols[static_cast<std::size_t>(i)]);
      if (v < forbidden) {
        sum += v;
        ++n;
      }
    }
    // More assignments first, then lower cost (what gating + min-cost means).
    if (n > best_n || (n == best_n && sum < best)) {
      best_n = n;
      best = sum;
    }
  } while (std::next_permutation(cols.begin(), cols.end()));
  *count = best_n;
  return best;
}
}  // namespace

TEST_CASE("Hungarian assignment equals brute force on random gated matrices") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 10);
  for (int trial = 0; trial < 200; ++trial) {
    const int rows = 1 + trial % 4, cols = rows + (trial / 4) % 3;
    Eigen::MatrixXd c(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) c(i, j) = u(rng);
    const double gate = 6.0;
    const auto a = solve_assignment(c, gate);
    double sum = 0;
    int n = 0;
    std::vector<int> used;
    for (int i = 0; i < rows; ++i) {
      const int j = a[static_cast<std::size_t>(i)];
      if (j < 0) continue;
      CHECK(c(i, j) < gate);
      CHECK(std::find(used.begin(), used.end(), j) == used.end());
      used.push_back(j);
      sum += c(i, j);
      ++n;
    }
    int bn = 0;
    const double bsum = brute_force(c, gate, &bn);
    CAPTURE(trial);
    CHECK(n == bn);
    CHECK(sum == doctest::Approx(bsum));
  }
}

TEST_CASE("assignment with more rows than columns, and empty inputs") {
  Eigen::MatrixXd c(3, 1);
  c << 5, 1, 3;
  const auto a = solve_assignment(c, 100);
  CHECK(a == std::vector<int>{-1, 0, -1});
  CHECK(solve_assignment(Eigen::MatrixXd(0, 3), 1).empty());
  CHECK(solve_assignment(Eigen::MatrixXd(2, 0), 1) == std::vector<int>{-1, -1});
}

TEST_CASE("constant-velocity Kalman filter converges on a walking target and is consistent") {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 0.05);
  ConstantVelocityKalman kf({0, 0}, 0.01, 1.0);
  const Eigen::Vector2d v(1.2, -0.5);
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * 0.05 * 0.05;
  double nees_sum = 0;
  int nees_n = 0;
  for (int k = 1; k <= 200; ++k) {
    const double t = k * 0.1;
    kf.predict(0.1, 0.3);
    const Eigen::Vector2d truth = v * t;
    kf.update(truth + Eigen::Vector2d(n(rng), n(rng)), R);
    if (k > 50) {
      const Eigen::Vector2d e = kf.position() - truth;
      nees_sum += e.dot(kf.covariance().topLeftCorner<2, 2>().ldlt().solve(e));
      ++nees_n;
    }
  }
  CHECK((kf.velocity() - v).norm() < 0.1);
  // Normalised estimation error squared averages to the dimension (2) for a consistent filter.
  CHECK(nees_sum / nees_n < 4.0);
  CHECK(kf.mahalanobis2(kf.position(), R) == doctest::Approx(0.0));
  CHECK(kf.limit_speed(0.5));
  CHECK(kf.velocity().norm() == doctest::Approx(0.5));
  CHECK_FALSE(kf.limit_speed(0.5 + 1e-9));
}
