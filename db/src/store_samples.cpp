// Store: raw samples (append-only) and results derived from them.
#include <SQLiteCpp/Transaction.h>

#include <cmath>
#include <map>
#include <tuple>

#include "rig/common/alignment.hpp"
#include "rig/db/store.hpp"
#include "sample_sql.hpp"
#include "store_util.hpp"

namespace rig::db {

void Store::append_force(Id trial, std::span<const common::ForceSample> s) {
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  require_trial(trial);
  std::int64_t seq = detail::next_seq(sql(), detail::RawTable::force, trial);
  detail::SampleInserter ins(sql());
  for (const auto& x : s) ins.force(trial, seq++, x);
  tx.commit();
}

void Store::append_position(Id trial, std::span<const common::PositionSample> s) {
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  require_trial(trial);
  std::int64_t seq = detail::next_seq(sql(), detail::RawTable::position, trial);
  detail::SampleInserter ins(sql());
  for (const auto& x : s) ins.position(trial, seq++, x);
  tx.commit();
}

void Store::append_phases(Id trial, std::span<const common::PhaseEvent> s) {
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  require_trial(trial);
  std::int64_t seq = detail::next_seq(sql(), detail::RawTable::phase, trial);
  detail::SampleInserter ins(sql());
  for (const auto& x : s) ins.phase(trial, seq++, x);
  tx.commit();
}

common::RawTrialData Store::load_raw(Id trial) {
  // One read transaction: a consistent snapshot while the writer keeps appending.
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::DEFERRED);
  common::RawTrialData raw;
  {
    SQLite::Statement q(sql(), "SELECT contact_travel_mm, t0_mono_ns FROM trials WHERE id = :id");
    q.bind(":id", trial);
    if (!q.executeStep()) throw StoreError("no trial " + std::to_string(trial));
    raw.contact_travel_mm = q.getColumn(0).isNull() ? 0.0 : q.getColumn(0).getDouble();
    raw.t0_mono_ns = q.getColumn(1).isNull() ? 0 : q.getColumn(1).getInt64();
  }
  {
    SQLite::Statement q(sql(), "SELECT mono_ns, wall_ns, force_n, stable, overload, net FROM force_samples "
                               "WHERE trial_id = :id ORDER BY seq");
    q.bind(":id", trial);
    while (q.executeStep()) {
      common::ForceSample f;
      f.mono_ns = q.getColumn(0).getInt64();
      f.wall_ns = q.getColumn(1).getInt64();
      f.force_n = q.getColumn(2).getDouble();
      f.stable = q.getColumn(3).getInt() != 0;
      f.overload = q.getColumn(4).getInt() != 0;
      f.net = q.getColumn(5).getInt() != 0;
      raw.force.push_back(f);
    }
  }
  {
    SQLite::Statement q(sql(), "SELECT mono_ns, wall_ns, travel_mm FROM position_samples WHERE trial_id = :id ORDER BY seq");
    q.bind(":id", trial);
    while (q.executeStep()) {
      raw.position.push_back({q.getColumn(0).getInt64(), q.getColumn(1).getInt64(), q.getColumn(2).getDouble()});
    }
  }
  {
    SQLite::Statement q(sql(), "SELECT mono_ns, phase FROM phase_events WHERE trial_id = :id ORDER BY seq");
    q.bind(":id", trial);
    while (q.executeStep()) {
      const std::string name = q.getColumn(1).getString();
      auto p = common::phase_from_string(name);
      if (!p) throw StoreError("trial " + std::to_string(trial) + ": unknown phase '" + name + "' in phase_events");
      raw.phases.push_back({q.getColumn(0).getInt64(), *p});
    }
  }
  tx.commit();
  return raw;
}

namespace {
common::TrialResults compute(Store& s, Id trial) { return common::analyse(common::align(s.load_raw(trial))); }
}  // namespace

common::TrialResults Store::compute_results(Id trial) {
  const common::TrialResults r = compute(*this, trial);
  const auto now = detail::stamp();
  SQLite::Statement q(sql(),
                      "INSERT OR REPLACE INTO results (trial_id, algorithm_version, computed_wall_ns, computed_at, "
                      "n_samples, has_penetration, has_extraction, compressive_n, compressive_at_mm, adhesive_n, "
                      "adhesive_at_mm, penetration_work_j, extraction_work_j) VALUES (:trial, :version, :ns, :at, "
                      ":n, :hp, :he, :c, :c_at, :a, :a_at, :wp, :we)");
  q.bind(":trial", trial);
  q.bind(":version", kResultsAlgorithmVersion);
  q.bind(":ns", now.wall_ns);
  q.bind(":at", now.iso);
  q.bind(":n", static_cast<std::int64_t>(r.n_samples));
  q.bind(":hp", r.has_penetration ? 1 : 0);
  q.bind(":he", r.has_extraction ? 1 : 0);
  q.bind(":c", r.compressive_n);
  q.bind(":c_at", r.compressive_at_mm);
  q.bind(":a", r.adhesive_n);
  q.bind(":a_at", r.adhesive_at_mm);
  q.bind(":wp", r.penetration_work_j);
  q.bind(":we", r.extraction_work_j);
  q.exec();
  return r;
}

std::optional<ResultsRecord> Store::results(Id trial) {
  SQLite::Statement q(sql(),
                      "SELECT algorithm_version, computed_at, n_samples, has_penetration, has_extraction, "
                      "compressive_n, compressive_at_mm, adhesive_n, adhesive_at_mm, penetration_work_j, "
                      "extraction_work_j FROM results WHERE trial_id = :trial AND algorithm_version = :version");
  q.bind(":trial", trial);
  q.bind(":version", kResultsAlgorithmVersion);
  if (!q.executeStep()) return std::nullopt;
  ResultsRecord rec;
  rec.trial_id = trial;
  rec.algorithm_version = q.getColumn(0).getInt();
  rec.computed_at = q.getColumn(1).getString();
  auto& r = rec.results;
  r.n_samples = static_cast<std::size_t>(q.getColumn(2).getInt64());
  r.has_penetration = q.getColumn(3).getInt() != 0;
  r.has_extraction = q.getColumn(4).getInt() != 0;
  r.compressive_n = q.getColumn(5).getDouble();
  r.compressive_at_mm = q.getColumn(6).getDouble();
  r.adhesive_n = q.getColumn(7).getDouble();
  r.adhesive_at_mm = q.getColumn(8).getDouble();
  r.penetration_work_j = q.getColumn(9).getDouble();
  r.extraction_work_j = q.getColumn(10).getDouble();
  return rec;
}

common::TrialResults Store::results_or_compute(Id trial) {
  if (auto r = results(trial)) return r->results;
  return compute(*this, trial);
}

std::vector<ReplicateSeries> Store::replicate_series() {
  // Condition = texture x water content (to 0.1 %) x method (name, version). Water content
  // is the specimen's target value; rounding merges 10 and 10.0000001. Excluded trials
  // are named with their condition but give no values; a condition whose every trial is
  // excluded is no series.
  using Key = std::tuple<std::string, long long, std::string, int>;
  std::map<Key, ReplicateSeries> groups;
  std::map<Key, std::pair<std::vector<double>, std::vector<double>>> values;
  for (const auto& t : list_trials()) {
    if (t.status != TrialStatus::completed) continue;
    const Key k{t.texture, std::llround(t.water_content_pct * 10.0), t.method_name, t.method_version};
    auto [it, fresh] = groups.try_emplace(k);
    if (fresh) {
      it->second.key = {t.texture, std::llround(t.water_content_pct * 10.0) / 10.0, t.method_name,
                        t.method_version, 0.0};
      if (auto m = method(t.method_id)) it->second.key.penetration_speed_mm_min = m->method.penetration_speed_mm_min;
    }
    if (t.exclusion) {
      it->second.excluded_trial_ids.push_back(t.id);
      continue;
    }
    it->second.trial_ids.push_back(t.id);
    const auto r = results_or_compute(t.id);
    // A phase that did not happen has no peak: 0 N would be a replicate that was never measured.
    if (r.has_penetration) values[k].first.push_back(r.compressive_n);
    if (r.has_extraction) values[k].second.push_back(r.adhesive_n);
  }
  std::vector<ReplicateSeries> out;
  for (auto& [k, s] : groups) {
    if (s.trial_ids.empty()) continue;
    s.compressive_n = common::summarize(values[k].first);
    s.adhesive_n = common::summarize(values[k].second);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace rig::db
