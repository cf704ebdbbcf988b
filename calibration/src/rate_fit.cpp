#include "rig/calibration/rate_fit.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace rig::calibration {
namespace {

double mean_of(const std::vector<double>& v, std::span<const std::size_t> idx) {
  double s = 0;
  for (std::size_t i : idx) s += v[i];
  return s / static_cast<double>(idx.size());
}

// Least-squares slope of y on x.
double slope(std::span<const double> x, std::span<const double> y) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxy / sxx;
}

double bounded(double b) { return std::clamp(b, 0.0, kMaxRateExponent); }

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(pos);
  const double t = pos - static_cast<double>(k);
  return k + 1 < v.size() ? v[k] * (1 - t) + v[k + 1] * t : v[k];
}

}  // namespace

RateFit fit_rate_exponent(std::span<const SpeedCompression> speeds, double force_exponent, std::uint64_t seed,
                          int resamples) {
  if (speeds.size() < 2) throw std::invalid_argument("rate fit: needs the compression at two speeds at least");
  if (!(force_exponent > 0)) throw std::invalid_argument("rate fit: the force exponent p must be > 0");
  const std::size_t n = speeds.front().compressive_n.size();
  std::vector<double> lv, lg;
  for (const auto& s : speeds) {
    if (!(s.speed_mm_min > 0) || !(s.shear_modulus_pa > 0))
      throw std::invalid_argument("rate fit: a speed and its fitted G must be > 0");
    if (s.compressive_n.empty()) throw std::invalid_argument("rate fit: a speed has no compressive peaks");
    lv.push_back(std::log(s.speed_mm_min));
    lg.push_back(std::log(s.shear_modulus_pa));
  }
  if (std::all_of(lv.begin(), lv.end(), [&](double x) { return x == lv.front(); }))
    throw std::invalid_argument("rate fit: the speeds must differ");
  // Beds are paired across speeds when every speed has all of them; a run that failed at one
  // speed breaks the pairing, and each speed is then resampled on its own.
  const bool paired = std::all_of(speeds.begin(), speeds.end(), [&](const auto& s) { return s.compressive_n.size() == n; });
  std::vector<double> log_mean;
  for (const auto& s : speeds) {
    std::vector<std::size_t> all(s.compressive_n.size());
    std::iota(all.begin(), all.end(), std::size_t{0});
    const double m = mean_of(s.compressive_n, all);
    if (!(m > 0)) throw std::invalid_argument("rate fit: a seed-mean compressive peak must be > 0");
    log_mean.push_back(std::log(m));
  }
  RateFit f;
  f.seeds = n;
  for (const auto& s : speeds) f.seeds = std::min(f.seeds, s.compressive_n.size());
  f.raw_exponent = slope(lv, lg);
  f.exponent = bounded(f.raw_exponent);
  if (f.raw_exponent < 0)
    f.note = "the fitted stiffness falls with speed (slope " + std::to_string(f.raw_exponent) + "): beta bounded at 0";
  else if (f.raw_exponent > kMaxRateExponent)
    f.note = "the fitted stiffness rises faster than the speed allows (slope " + std::to_string(f.raw_exponent) +
             "): beta bounded at the maximum";

  if (f.seeds < 5) {
    if (!f.note.empty()) f.note += "; ";
    f.note += "fewer than 5 seeds: the bootstrap interval understates the seeds' noise";
  }
  if (!paired) {
    if (!f.note.empty()) f.note += "; ";
    f.note += "runs failed at some speed: its beds resampled on their own (not paired)";
  }
  std::mt19937_64 rng(seed);
  std::vector<double> betas;
  betas.reserve(static_cast<std::size_t>(std::max(resamples, 0)));
  std::vector<std::size_t> idx;
  std::vector<double> lg_b(speeds.size());
  auto draw = [&](std::size_t size) {
    idx.resize(size);
    std::uniform_int_distribution<std::size_t> pick(0, size - 1);
    for (auto& i : idx) i = pick(rng);
  };
  for (int b = 0; b < resamples && f.seeds > 1; ++b) {
    if (paired) draw(n);
    bool ok = true;
    for (std::size_t k = 0; k < speeds.size(); ++k) {
      if (!paired) draw(speeds[k].compressive_n.size());
      const double m = mean_of(speeds[k].compressive_n, idx);
      if (!(m > 0)) { ok = false; break; }
      lg_b[k] = lg[k] - (std::log(m) - log_mean[k]) / force_exponent;
    }
    if (ok) betas.push_back(slope(lv, lg_b));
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
