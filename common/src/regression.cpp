#include "rig/common/regression.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace rig::common {

QuadraticFit fit_quadratic(std::span<const double> w, std::span<const double> y) {
  if (w.size() != y.size())
    throw std::invalid_argument("fit_quadratic: " + std::to_string(w.size()) + " x values vs " +
                                std::to_string(y.size()) + " y values");
  if (std::set<double>(w.begin(), w.end()).size() < 3)
    throw std::invalid_argument("fit_quadratic: needs at least 3 distinct x values");
  const std::size_t n = w.size();
  // Work in the centred variable x = w - m: the normal equations stay well conditioned.
  double m = 0.0;
  for (double v : w) m += v;
  m /= static_cast<double>(n);
  std::array<std::array<double, 4>, 3> A{};  // augmented [X^T X | X^T y]
  for (std::size_t k = 0; k < n; ++k) {
    const double x = w[k] - m;
    const std::array<double, 3> row{1.0, x, x * x};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) A[i][j] += row[i] * row[j];
      A[i][3] += row[i] * y[k];
    }
  }
  // Gaussian elimination with partial pivoting.
  for (int col = 0; col < 3; ++col) {
    int piv = col;
    for (int r = col + 1; r < 3; ++r)
      if (std::abs(A[r][col]) > std::abs(A[piv][col])) piv = r;
    std::swap(A[col], A[piv]);
    for (int r = col + 1; r < 3; ++r) {
      const double f = A[r][col] / A[col][col];
      for (int j = col; j < 4; ++j) A[r][j] -= f * A[col][j];
    }
  }
  std::array<double, 3> beta{};
  for (int i = 2; i >= 0; --i) {
    double s = A[i][3];
    for (int j = i + 1; j < 3; ++j) s -= A[i][j] * beta[j];
    beta[i] = s / A[i][i];
  }
  QuadraticFit f;
  f.n = n;
  // y = b0 + b1 (w - m) + b2 (w - m)^2 expanded in powers of w.
  f.c = beta[2];
  f.b = beta[1] - 2.0 * beta[2] * m;
  f.a = beta[0] - beta[1] * m + beta[2] * m * m;
  double ybar = 0.0;
  for (double v : y) ybar += v;
  ybar /= static_cast<double>(n);
  double ss_res = 0.0, ss_tot = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = w[k] - m;
    const double e = y[k] - (beta[0] + beta[1] * x + beta[2] * x * x);
    ss_res += e * e;
    ss_tot += (y[k] - ybar) * (y[k] - ybar);
  }
  f.r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 1.0;
  f.rmse = std::sqrt(ss_res / static_cast<double>(n));
  return f;
}

}  // namespace rig::common
