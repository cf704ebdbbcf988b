#include "rig/calibration/rate_fit.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace rig::calibration {
namespace {

double mean_of(std::span<const double> v, std::span<const std::size_t> idx) {
  double s = 0;
  for (std::size_t i : idx) s += v[i];
  return s / static_cast<double>(idx.size());
}

double bounded(double b) { return std::clamp(b, 0.0, kMaxRateExponent); }

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(pos);
  const double t = pos - static_cast<double>(k);
  return k + 1 < v.size() ? v[k] * (1 - t) + v[k + 1] * t : v[k];
}

// β through the origin: Σ x y / Σ x², y_k = ln F_k − ln F̄.
double slope_through_origin(std::span<const double> x, std::span<const double> ln_measured, double ln_twin_mean) {
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += x[k] * (ln_measured[k] - ln_twin_mean);
    sxx += x[k] * x[k];
  }
  return sxy / sxx;
}

}  // namespace

RateFit fit_rate_exponent(double reference_speed_mm_min, std::span<const double> twin_peaks_n,
                          std::span<const MeasuredCompression> other_speeds, std::uint64_t seed, int resamples) {
  if (other_speeds.empty()) throw std::invalid_argument("rate fit: needs the compression at two speeds at least");
  if (!(reference_speed_mm_min > 0)) throw std::invalid_argument("rate fit: the reference speed must be > 0");
  if (twin_peaks_n.empty()) throw std::invalid_argument("rate fit: the twin has no compressive peaks");
  std::vector<double> x, ly;
  for (const auto& s : other_speeds) {
    if (!(s.speed_mm_min > 0) || !(s.measured_n > 0))
      throw std::invalid_argument("rate fit: a speed and its measured compressive peak must be > 0");
    if (std::abs(s.speed_mm_min - reference_speed_mm_min) < 1e-9 * reference_speed_mm_min)
      throw std::invalid_argument("rate fit: the speeds must differ from the reference");
    x.push_back(std::log(s.speed_mm_min / reference_speed_mm_min));
    ly.push_back(std::log(s.measured_n));
  }
  std::vector<std::size_t> all(twin_peaks_n.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  const double mean = mean_of(twin_peaks_n, all);
  if (!(mean > 0)) throw std::invalid_argument("rate fit: the twin's seed-mean compressive peak must be > 0");

  RateFit f;
  f.seeds = twin_peaks_n.size();
  f.raw_exponent = slope_through_origin(x, ly, std::log(mean));
  f.exponent = bounded(f.raw_exponent);
  if (f.raw_exponent < 0)
    f.note = "the measured compression falls with speed (slope " + std::to_string(f.raw_exponent) + "): beta bounded at 0";
  else if (f.raw_exponent > kMaxRateExponent)
    f.note = "the measured compression rises faster than the speed allows (slope " + std::to_string(f.raw_exponent) +
             "): beta bounded at the maximum";
  if (f.seeds < 5) {
    if (!f.note.empty()) f.note += "; ";
    f.note += "fewer than 5 seeds: the bootstrap interval understates the seeds' noise";
  }
  std::mt19937_64 rng(seed);
  std::vector<double> betas;
  betas.reserve(static_cast<std::size_t>(std::max(resamples, 0)));
  std::vector<std::size_t> idx(twin_peaks_n.size());
  std::uniform_int_distribution<std::size_t> pick(0, twin_peaks_n.size() - 1);
  for (int b = 0; b < resamples && f.seeds > 1; ++b) {
    for (auto& i : idx) i = pick(rng);
    const double m = mean_of(twin_peaks_n, idx);
    if (m > 0) betas.push_back(slope_through_origin(x, ly, std::log(m)));
  }
  if (betas.size() >= 2) {
    const double mb = std::accumulate(betas.begin(), betas.end(), 0.0) / static_cast<double>(betas.size());
    double ss = 0;
    for (double b : betas) ss += (b - mb) * (b - mb);
    f.se = std::sqrt(ss / static_cast<double>(betas.size() - 1));
    f.ci_low = bounded(quantile(betas, 0.025));
    f.ci_high = bounded(quantile(betas, 0.975));
  } else {
    f.ci_low = f.ci_high = f.exponent;
  }
  return f;
}

PooledRate pool_rate_exponents(std::span<const RateFit> fits) {
  PooledRate p;
  p.conditions = fits.size();
  if (fits.empty()) return p;
  double min_se = 0;
  for (const auto& f : fits)
    if (f.se > 0 && (min_se == 0 || f.se < min_se)) min_se = f.se;
  std::vector<double> var;
  for (const auto& f : fits) {
    const double se = f.se > 0 ? f.se : (min_se > 0 ? min_se : 1.0);
    var.push_back(se * se);
  }
  // Fixed-effect weights first, then DerSimonian and Laird's between-condition variance τ²
  // (the conditions' β differ by more than their seeds' noise: the soils differ), then the
  // random-effects mean with weights 1/(se² + τ²).
  double sw = 0, sww = 0, swb = 0;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const double w = 1.0 / var[i];
    sw += w;
    sww += w * w;
    swb += w * fits[i].exponent;
  }
  const double fixed = swb / sw;
  double q = 0;
  for (std::size_t i = 0; i < fits.size(); ++i) q += (fits[i].exponent - fixed) * (fits[i].exponent - fixed) / var[i];
  const double k = static_cast<double>(fits.size());
  const double tau2 = fits.size() >= 2 ? std::max(0.0, (q - (k - 1)) / (sw - sww / sw)) : 0.0;
  double sr = 0, srb = 0;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const double w = 1.0 / (var[i] + tau2);
    sr += w;
    srb += w * fits[i].exponent;
  }
  p.exponent = srb / sr;
  p.se = std::sqrt(1.0 / sr);
  p.between_sd = std::sqrt(tau2);
  p.ci_low = bounded(p.exponent - 1.96 * p.se);
  p.ci_high = bounded(p.exponent + 1.96 * p.se);
  return p;
}

}  // namespace rig::calibration
