#include "rig/common/anova.hpp"

#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <map>
#include <stdexcept>

namespace rig::common {
namespace {

std::size_t level_index(std::vector<std::string>& levels, const std::string& v) {
  auto it = std::find(levels.begin(), levels.end(), v);
  if (it != levels.end()) return static_cast<std::size_t>(it - levels.begin());
  levels.push_back(v);
  return levels.size() - 1;
}

// Residual sum of squares of the least-squares fit of y on the columns of X (column
// major), by modified Gram-Schmidt: y is orthogonalised against each column in turn;
// what is left is the residual. Columns that become (numerically) dependent are skipped.
double residual_ss(std::vector<std::vector<double>> cols, std::vector<double> y) {
  std::vector<std::vector<double>> q;
  for (auto& c : cols) {
    double norm0 = 0.0;
    for (double v : c) norm0 += v * v;
    for (const auto& qj : q) {
      double dot = 0.0;
      for (std::size_t i = 0; i < c.size(); ++i) dot += qj[i] * c[i];
      for (std::size_t i = 0; i < c.size(); ++i) c[i] -= dot * qj[i];
    }
    double norm = 0.0;
    for (double v : c) norm += v * v;
    if (norm <= 1e-20 * std::max(norm0, 1.0)) continue;
    norm = std::sqrt(norm);
    for (double& v : c) v /= norm;
    q.push_back(std::move(c));
  }
  for (const auto& qj : q) {
    double dot = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) dot += qj[i] * y[i];
    for (std::size_t i = 0; i < y.size(); ++i) y[i] -= dot * qj[i];
  }
  double ss = 0.0;
  for (double v : y) ss += v * v;
  return ss;
}

// Sum-to-zero coding of a factor with L levels: L - 1 columns; level k < L-1 is +1 in
// column k, the last level is -1 in every column.
double effect_code(std::size_t level, std::size_t column, std::size_t n_levels) {
  if (level == n_levels - 1) return -1.0;
  return level == column ? 1.0 : 0.0;
}

}  // namespace

TwoWayAnova two_way_anova(std::span<const AnovaObservation> obs, const std::string& a_name,
                          const std::string& b_name) {
  TwoWayAnova r;
  std::vector<std::size_t> ia, ib;
  std::vector<double> y;
  for (const auto& o : obs) {
    ia.push_back(level_index(r.a_levels, o.a));
    ib.push_back(level_index(r.b_levels, o.b));
    y.push_back(o.y);
  }
  const std::size_t na = r.a_levels.size(), nb = r.b_levels.size(), n = y.size();
  r.n = n;
  if (na < 2) throw std::invalid_argument("two_way_anova: factor '" + a_name + "' needs at least 2 levels");
  if (nb < 2) throw std::invalid_argument("two_way_anova: factor '" + b_name + "' needs at least 2 levels");
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> cell_n;
  for (std::size_t k = 0; k < n; ++k) ++cell_n[{ia[k], ib[k]}];
  for (std::size_t i = 0; i < na; ++i)
    for (std::size_t j = 0; j < nb; ++j)
      if (!cell_n.count({i, j}))
        throw std::invalid_argument("two_way_anova: no observation for " + a_name + " = '" + r.a_levels[i] +
                                    "', " + b_name + " = '" + r.b_levels[j] + "'");
  const std::size_t cells = na * nb;
  if (n <= cells)
    throw std::invalid_argument("two_way_anova: " + std::to_string(n) + " observations in " +
                                std::to_string(cells) + " cells leave no residual degrees of freedom");
  r.balanced = std::all_of(cell_n.begin(), cell_n.end(),
                           [&](const auto& kv) { return kv.second == cell_n.begin()->second; });

  // Effect-coded design: intercept | A (na-1) | B (nb-1) | AB ((na-1)(nb-1)).
  std::vector<double> ones(n, 1.0);
  std::vector<std::vector<double>> ca(na - 1, std::vector<double>(n)), cb(nb - 1, std::vector<double>(n)),
      cab((na - 1) * (nb - 1), std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t c = 0; c + 1 < na; ++c) ca[c][k] = effect_code(ia[k], c, na);
    for (std::size_t c = 0; c + 1 < nb; ++c) cb[c][k] = effect_code(ib[k], c, nb);
    for (std::size_t c1 = 0; c1 + 1 < na; ++c1)
      for (std::size_t c2 = 0; c2 + 1 < nb; ++c2) cab[c1 * (nb - 1) + c2][k] = ca[c1][k] * cb[c2][k];
  }
  auto design = [&](bool with_a, bool with_b, bool with_ab) {
    std::vector<std::vector<double>> cols{ones};
    if (with_a) cols.insert(cols.end(), ca.begin(), ca.end());
    if (with_b) cols.insert(cols.end(), cb.begin(), cb.end());
    if (with_ab) cols.insert(cols.end(), cab.begin(), cab.end());
    return cols;
  };
  const double sse_full = residual_ss(design(true, true, true), y);
  const double ss_a = residual_ss(design(false, true, true), y) - sse_full;
  const double ss_b = residual_ss(design(true, false, true), y) - sse_full;
  const double ss_ab = residual_ss(design(true, true, false), y) - sse_full;
  r.ss_total = residual_ss({ones}, y);

  r.residual = {"Residuals", sse_full, static_cast<double>(n - cells), 0.0, 0.0, 1.0};
  r.residual.ms = sse_full / r.residual.df;
  auto term = [&](const std::string& name, double ss, double df) {
    AnovaTerm t{name, std::max(ss, 0.0), df, 0.0, 0.0, 1.0};
    t.ms = t.ss / df;
    if (r.residual.ms > 0.0) {
      t.f = t.ms / r.residual.ms;
      boost::math::fisher_f dist(df, r.residual.df);
      t.p = boost::math::cdf(boost::math::complement(dist, t.f));
    } else {
      // Perfect replicate agreement: any between-cell variation is infinitely significant.
      t.f = t.ss > 0.0 ? HUGE_VAL : 0.0;
      t.p = t.ss > 0.0 ? 0.0 : 1.0;
    }
    return t;
  };
  r.a = term(a_name, ss_a, static_cast<double>(na - 1));
  r.b = term(b_name, ss_b, static_cast<double>(nb - 1));
  r.interaction = term(a_name + ":" + b_name, ss_ab, static_cast<double>((na - 1) * (nb - 1)));
  return r;
}

}  // namespace rig::common
