// Bit-identity regression: the twin's results must not change by a single bit when its code
// is restructured, or run on more threads (same binary flags). The stored curves in
// tests/sim/data/ were produced by this test itself (RIG_SIM_WRITE_GOLDEN=1); a change that
// alters them must regenerate them deliberately, in its own commit, saying why.
//  - Golden.ReplayCurveIsBitIdentical: a small-bed replay (seed 7), every curve sample.
//  - Golden.GenericBranchesAreBitIdentical: a polydisperse drop with a non-default EEPA
//    (n = 1.3, X = 4, so the general-power paths) between particles and Hertz–Mindlin on
//    the base and wall, every particle's state after the run.
//  - both again on 2 and 3 threads per run (Simulation::set_threads), against the same files.
// The figures are hex floats (%a): exact. The twin is built without floating-point
// contraction and fuses its multiply-adds with std::fma (exactly rounded everywhere), so
// they depend on the source and on libm's pow/cbrt, not on -march or on inlining;
// regenerate them for another C library.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "rig/sim/simulation.hpp"
#include "rig/sim/state.hpp"
#include "small_bed.hpp"

namespace rig::sim {
namespace {

std::string data_path(const char* name) { return std::string(RIG_SIM_TEST_DATA_DIR) + "/" + name; }

std::string hex(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

// Rows of hex floats, one row per line, comma-separated.
using Table = std::vector<std::vector<double>>;

std::string to_text(const std::string& header, const Table& t) {
  std::string s = header + "\n";
  for (const auto& row : t) {
    for (std::size_t k = 0; k < row.size(); ++k) s += (k ? "," : "") + hex(row[k]);
    s += "\n";
  }
  return s;
}

// Writes the table when RIG_SIM_WRITE_GOLDEN is set, otherwise compares it with the file.
void check_golden(const char* name, const std::string& header, const Table& t) {
  const std::string text = to_text(header, t);
  if (std::getenv("RIG_SIM_WRITE_GOLDEN")) {
    std::ofstream(data_path(name)) << text;
    GTEST_SKIP() << "wrote " << data_path(name);
  }
  std::ifstream f(data_path(name));
  ASSERT_TRUE(f) << "missing " << data_path(name);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string want = ss.str();
  if (want == text) return;
  // Name the first differing line (not the whole file).
  std::istringstream a(want), b(text);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, la)), more_b = static_cast<bool>(std::getline(b, lb));
    if (!more_a && !more_b) break;
    if (!more_a) la.clear();
    if (!more_b) lb.clear();
    if (la != lb) FAIL() << name << " line " << line << ": stored '" << la << "', now '" << lb << "'";
  }
  FAIL() << name << ": differs";
}

// The small-bed replay (seed 7), settled and replayed with `threads` threads per run.
Table replay_table(int threads, std::size_t min_particles_per_thread = 0) {
  auto p = testing::small_params();
  p.replay.extraction_speedup = 20;  // short, not validated: what is tested is identity
  p.replay.allow_unvalidated_speedup = true;
  p.replay.end_when_free_mm = 0;
  p.particle_tool.surface_energy_j_m2 = 0.3;
  p.particle_tool.pull_off_force_n = -0.02;
  const Bed bed = settle_bed(p, testing::small_specimen(), 7, {}, threads, min_particles_per_thread);
  const TwinRun r = run_on_bed(bed, p, testing::small_method(4.0), {}, threads, min_particles_per_thread);
  Table t;
  for (const auto& s : r.curve)
    t.push_back({s.t_s, s.displacement_mm, s.force_n, static_cast<double>(static_cast<int>(s.phase))});
  t.push_back({r.peaks.compressive_n, r.peaks.compressive_at_mm, r.peaks.adhesive_n, r.peaks.adhesive_at_mm});
  t.push_back({static_cast<double>(bed.particle_count), bed.particle_density_kg_m3, bed.height_mm,
               static_cast<double>(r.steps)});
  return t;
}
const char* const kReplayHeader = "t_s,displacement_mm,force_n,phase (last rows: peaks; bed, steps)";

// The polydisperse drop: every particle's state after the run.
Table generic_table(int threads, int steps = 40000) {
  SimConfig c;
  c.particle_particle.slope_exponent = 1.3;
  c.particle_particle.tensile_exponent = 4.0;
  c.particle_particle.plasticity_ratio = 0.5;
  c.particle_particle.surface_energy_j_m2 = 0.5;
  c.particle_particle.pull_off_force_n = -0.002;
  c.particle_container.model = NormalModel::hertz_mindlin;
  c.particle_container.surface_energy_j_m2 = 0.0;
  c.particle_container.pull_off_force_n = 0.0;
  c.wall_radius_m = 0.0105;
  c.dt_s = 2e-6;
  Simulation s(c);
  s.set_threads(threads, 0);  // 0: threads on 40 particles (the product waits for 1,000 a thread)
  s.set_density(2700);
  // A loose column of 40 spheres of radii 1.6–2.4 mm (polydisperse: per-pair constants).
  for (int k = 0; k < 40; ++k) {
    const double r = 1.6e-3 + 0.02e-3 * ((k * 7) % 41);
    const double x = 6e-3 * ((k % 3) - 1) + 0.3e-3 * (k % 5), y = 6e-3 * (((k / 3) % 3) - 1);
    s.add_particle(x, y, 3e-3 + 5e-3 * (k / 9), r, 0.01 * (k % 4) - 0.015, 0.0, -0.2);
  }
  s.run(static_cast<std::uint64_t>(steps));
  const auto& P = s.particles();
  Table t;
  for (std::size_t i = 0; i < P.size(); ++i)
    t.push_back({P.x[i], P.y[i], P.z[i], P.vx[i], P.vy[i], P.vz[i], P.wx[i], P.wy[i], P.wz[i]});
  t.push_back({static_cast<double>(s.active_pair_contacts()), s.kinetic_energy_j()});
  return t;
}
const char* const kGenericHeader = "x,y,z,vx,vy,vz,wx,wy,wz (last row: contacts, KE)";

TEST(Golden, ReplayCurveIsBitIdentical) {
  check_golden("golden_replay_seed7.csv", kReplayHeader, replay_table(1));
}

TEST(Golden, GenericBranchesAreBitIdentical) {
  check_golden("golden_generic_drop.csv", kGenericHeader, generic_table(1));
}

// Simulation::set_threads, with threads even on these small beds: the replay gives the
// stored bits on 2 threads; the drop (polydisperse, Hertz on the walls) on 3 threads, which
// leave ranges of unequal length and pairs across them, the 1-thread bits after 4,000 steps
// (a hand-off costs more than a step of 40 particles: the whole drop would take minutes on a
// busy machine).
TEST(Golden, ReplayCurveIsTheSameOnTwoThreads) {
  if (std::getenv("RIG_SIM_WRITE_GOLDEN")) GTEST_SKIP() << "writing: the 1-thread test writes the file";
  check_golden("golden_replay_seed7.csv", kReplayHeader, replay_table(2));
}

TEST(Golden, GenericBranchesAreTheSameOnThreeThreads) {
  EXPECT_EQ(to_text("", generic_table(3, 4000)), to_text("", generic_table(1, 4000)));
}

}  // namespace
}  // namespace rig::sim
