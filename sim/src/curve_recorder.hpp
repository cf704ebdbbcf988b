#pragma once
// Streaming form of common::decimate: every step's sample goes in, each bucket keeps its
// minimum- and maximum-force samples in time order, the first and last samples are kept.
// Buckets never straddle a phase change, so per-phase peaks are exact (common::analyse of
// the decimated curve equals that of the full one).
#include <cstdint>

#include "rig/common/curve.hpp"

namespace rig::sim::detail {

class CurveRecorder {
 public:
  void set_bucket(std::uint64_t steps) { bucket_ = steps < 1 ? 1 : steps; }
  void push(const common::CurveSample& s) {
    if (!has_first_) { out_.push_back(s); has_first_ = true; last_ = s; return; }
    if (n_ > 0 && (s.phase != lo_.phase || n_ >= bucket_)) flush();
    if (n_ == 0) { lo_ = hi_ = s; lo_i_ = hi_i_ = 0; }
    else {
      if (s.force_n < lo_.force_n) { lo_ = s; lo_i_ = n_; }
      if (s.force_n > hi_.force_n) { hi_ = s; hi_i_ = n_; }
    }
    ++n_;
    last_ = s;
    last_i_ = n_ - 1;
  }
  common::Curve finish() {
    // The last sample is kept on its own; drop it from the open bucket if it is its extreme.
    if (n_ > 0) flush(true);
    if (has_first_ && (out_.size() < 2 || out_.back().t_s != last_.t_s)) out_.push_back(last_);
    return std::move(out_);
  }

 private:
  void flush(bool final = false) {
    const bool lo_first = lo_i_ <= hi_i_;
    const common::CurveSample& a = lo_first ? lo_ : hi_;
    const common::CurveSample& b = lo_first ? hi_ : lo_;
    const std::uint64_t ia = lo_first ? lo_i_ : hi_i_, ib = lo_first ? hi_i_ : lo_i_;
    if (!(final && ia == last_i_)) out_.push_back(a);
    if (ia != ib && !(final && ib == last_i_)) out_.push_back(b);
    n_ = 0;
  }
  common::Curve out_;
  common::CurveSample lo_, hi_, last_;
  std::uint64_t lo_i_ = 0, hi_i_ = 0, last_i_ = 0, n_ = 0, bucket_ = 1;
  bool has_first_ = false;
};

}  // namespace rig::sim::detail
