#pragma once
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace rig::common {

// Two-way analysis of variance with interaction (fixed effects), as the paper runs on
// the replicate trials with factors soil texture x water content (§3.4):
//   y_ijk = mu + alpha_i + beta_j + (alpha beta)_ij + e_ijk.
// Sums of squares are Type III, computed as the increase of the residual sum of squares
// when a term's sum-to-zero (effect-coded) columns are dropped from the full model; for a
// balanced design (equal replicates per cell) they equal the textbook formulas
// (Montgomery, Design and Analysis of Experiments, ch. 5). F = MS_term / MS_error and
// p = P(F_{df_term, df_error} > F) from Boost.Math's fisher_f distribution.
struct AnovaObservation {
  std::string a;  // level of the first factor (e.g. texture)
  std::string b;  // level of the second factor (e.g. water content "20")
  double y = 0.0;
};

struct AnovaTerm {
  std::string name;
  double ss = 0.0;
  double df = 0.0;
  double ms = 0.0;
  double f = 0.0;  // 0 for the residual row
  double p = 1.0;  // 1 for the residual row
};

struct TwoWayAnova {
  std::vector<std::string> a_levels, b_levels;  // in order of first appearance
  AnovaTerm a, b, interaction, residual;
  double ss_total = 0.0;  // about the grand mean
  std::size_t n = 0;
  bool balanced = false;  // every cell has the same number of replicates
};

// Throws std::invalid_argument if a factor has fewer than 2 levels, a cell (a, b) has no
// observation (Type III is undefined there), or there are no residual degrees of freedom
// (at least one cell needs 2 replicates).
TwoWayAnova two_way_anova(std::span<const AnovaObservation> obs, const std::string& a_name = "A",
                          const std::string& b_name = "B");

}  // namespace rig::common
