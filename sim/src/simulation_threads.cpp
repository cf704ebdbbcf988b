// Simulation's forces on several threads (set_threads > 1), bit for bit the serial ones.
//
// The serial loop walks the pair list once and adds each contact's force to both of its
// particles as it goes, so a particle's force is the sum of its contacts in pair-list order,
// then its base, wall and tool contacts. Here the same sums are made in the same order
// without two threads ever writing one particle:
//  1. the pairs, cut into ranges: each contact is evaluated (the same kernel,
//     simulation_kernels.hpp) into its own slot of pair_out_, its history updated in place;
//  2. the particles, cut into ranges: each starts from its weight, adds its contacts' slots
//     in pair-list order (pair_index_, built with the list) and then its surface contacts;
//  3. the tool's reaction summed over the particles in index order, as the serial loop does.
// Without a pore field the step's last half kick of a particle follows its force in pass 2.
// Floating-point addition is not associative, so that order is the whole point: any other
// would give a different (equally valid) chaotic trajectory per thread count.
#include <variant>

#include "simulation_kernels.hpp"
#include "step_pool.hpp"

namespace rig::sim {

// Per particle, the pairs it is in, in list order: k << 1 for i, k << 1 | 1 for j.
void Simulation::build_pair_index() {
  const std::size_t n = p_.size();
  pair_index_start_.assign(n + 1, 0);
  for (const auto& e : pairs_) {
    ++pair_index_start_[e.i + 1];
    ++pair_index_start_[e.j + 1];
  }
  for (std::size_t i = 0; i < n; ++i) pair_index_start_[i + 1] += pair_index_start_[i];
  pair_index_.resize(2 * pairs_.size());
  std::vector<std::uint32_t> fill(pair_index_start_.begin(), pair_index_start_.end() - 1);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto code = static_cast<std::uint32_t>(k << 1);
    pair_index_[fill[pairs_[k].i]++] = code;
    pair_index_[fill[pairs_[k].j]++] = code | 1u;
  }
  pair_index_valid_ = true;
}

bool Simulation::threaded_forces(bool kick) {
  std::visit([&](const auto& pp, const auto& pc, const auto& pt) { threaded_forces(pp, pc, pt, kick); }, law_pp_,
             law_pc_, law_pt_);
  return kick;
}

template <class PP, class PC, class PT>
void Simulation::threaded_forces(const PP& pp, const PC& pc, const PT& pt, bool kick) {
  const std::size_t n = p_.size(), np = pairs_.size();
  if (!pair_index_valid_ || pair_index_start_.size() != n + 1) build_pair_index();
  pair_out_.resize(np);
  pair_touching_.resize(np);
  tool_dfz_.resize(n);
  tool_touching_.resize(n);

  auto pairs_job = [&](std::size_t begin, std::size_t end) {
    detail::ContactInput c{};
    pair_family_constants(pp, c);
    const bool mono = uniform_;
    for (std::size_t k = begin; k < end; ++k) pair_touching_[k] = pair_force(pp, pairs_[k], c, mono, pair_out_[k]);
  };
  pool_->for_ranges(np, pairs_job);

  auto particles_job = [&](std::size_t begin, std::size_t end) {
    detail::ContactInput c, kpc, kpt;
    surface_family_constants(pc, pt, c, kpc, kpt);
    const double g = cfg_.gravity_m_s2;
    for (std::size_t i = begin; i < end; ++i) {
      double fx = 0.0, fy = 0.0, fz = -g * p_.m[i], tx = 0.0, ty = 0.0, tz = 0.0;
      for (std::uint32_t s = pair_index_start_[i]; s < pair_index_start_[i + 1]; ++s) {
        const std::uint32_t code = pair_index_[s], k = code >> 1;
        if (!pair_touching_[k]) continue;
        const detail::PairForce& f = pair_out_[k];
        if (code & 1u) {  // i is this pair's j
          fx -= f.fx; fy -= f.fy; fz -= f.fz;
          tx += f.tjx; ty += f.tjy; tz += f.tjz;
        } else {
          fx += f.fx; fy += f.fy; fz += f.fz;
          tx += f.tix; ty += f.tiy; tz += f.tiz;
        }
      }
      p_.fx[i] = fx; p_.fy[i] = fy; p_.fz[i] = fz;
      p_.tx[i] = tx; p_.ty[i] = ty; p_.tz[i] = tz;
      tool_touching_[i] = surfaces_of(i, pc, pt, kpc, kpt, c, tool_dfz_[i]);
      if (kick) half_kick(i, i + 1);
    }
  };
  pool_->for_ranges(n, particles_job);

  tool_fz_ = 0.0;
  std::size_t tool_contacts = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!tool_touching_[i]) continue;
    tool_fz_ -= tool_dfz_[i];  // reaction on the tool
    ++tool_contacts;
  }
  tool_contacts_ = tool_contacts;
}

}  // namespace rig::sim
