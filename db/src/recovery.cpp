// Recovery files (recovery.hpp): the durable write and the idempotent import.
#include "rig/db/recovery.hpp"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "rig/db/store.hpp"
#include "sample_sql.hpp"
#include "store_util.hpp"

namespace rig::db {

namespace {

std::error_code last_error() { return {errno, std::generic_category()}; }

// write(2) until everything is out (a short write is not an error by itself).
std::error_code write_all(int fd, const std::string& data) {
  std::size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = ::write(fd, data.data() + off, data.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return last_error();
    off += static_cast<std::size_t>(n);
  }
  return {};
}

// The rename is only durable once the directory entry is: fsync the directory too.
std::error_code fsync_dir(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return last_error();
  std::error_code ec;
  if (::fsync(fd) != 0) ec = last_error();
  ::close(fd);
  return ec;
}

bool sample_stored(SQLite::Database& db, detail::RawTable t, Id trial, std::int64_t seq) {
  const char* sql = t == detail::RawTable::force      ? "SELECT 1 FROM force_samples WHERE trial_id = ? AND seq = ?"
                    : t == detail::RawTable::position ? "SELECT 1 FROM position_samples WHERE trial_id = ? AND seq = ?"
                                                      : "SELECT 1 FROM phase_events WHERE trial_id = ? AND seq = ?";
  SQLite::Statement q(db, sql);
  q.bind(1, trial);
  q.bind(2, seq);
  return q.executeStep();
}

std::string trial_status(SQLite::Database& db, Id trial) {
  SQLite::Statement q(db, "SELECT status FROM trials WHERE id = ?");
  q.bind(1, trial);
  return q.executeStep() ? q.getColumn(0).getString() : std::string();
}

// One record of a recovery file into the open transaction; counts what it did.
void import_record(SQLite::Database& db, detail::SampleInserter& ins, const nlohmann::json& j,
                   const std::string& operator_name, RecoveryImport& out) {
  const std::string kind = j.at("kind").get<std::string>();
  const Id trial = j.at("trial_id").get<Id>();
  const std::string status = trial_status(db, trial);
  if (status.empty()) {
    ++out.unknown_trial;
    return;
  }
  auto raw = [&](detail::RawTable t, auto insert, std::size_t& count) {
    const std::int64_t seq = j.at("seq").get<std::int64_t>();
    if (sample_stored(db, t, trial, seq)) {
      ++out.already_stored;
      return;
    }
    insert(seq);
    ++count;
  };
  if (kind == "force") {
    common::ForceSample s;
    s.mono_ns = j.at("mono_ns").get<std::int64_t>();
    s.wall_ns = j.at("wall_ns").get<std::int64_t>();
    s.force_n = j.at("force_n").get<double>();
    s.stable = j.at("stable").get<bool>();
    s.overload = j.at("overload").get<bool>();
    s.net = j.at("net").get<bool>();
    raw(detail::RawTable::force, [&](std::int64_t seq) { ins.force(trial, seq, s); }, out.force);
  } else if (kind == "position") {
    common::PositionSample p;
    p.mono_ns = j.at("mono_ns").get<std::int64_t>();
    p.wall_ns = j.at("wall_ns").get<std::int64_t>();
    p.travel_mm = j.at("travel_mm").get<double>();
    raw(detail::RawTable::position, [&](std::int64_t seq) { ins.position(trial, seq, p); }, out.position);
  } else if (kind == "phase") {
    common::PhaseEvent e;
    e.mono_ns = j.at("mono_ns").get<std::int64_t>();
    const auto phase = common::phase_from_string(j.at("phase").get<std::string>());
    if (!phase) throw StoreError("unknown phase '" + j.at("phase").get<std::string>() + "'");
    e.phase = *phase;
    raw(detail::RawTable::phase, [&](std::int64_t seq) { ins.phase(trial, seq, e); }, out.phase);
  } else if (kind == "contact") {
    detail::set_contact(db, trial, j.at("contact_travel_mm").get<double>(), j.at("t0_mono_ns").get<std::int64_t>());
    ++out.contact;
  } else if (kind == "finish") {
    if (status != "running") {
      ++out.already_stored;
      return;
    }
    const auto st = trial_status_from_string(j.at("status").get<std::string>());
    if (!st || *st == TrialStatus::running) throw StoreError("bad finish status");
    const Caller caller{j.value("caller_uid", std::int64_t{-1}), j.value("caller_user", std::string())};
    detail::finish_trial(db, j.value("operator", operator_name), caller, trial, *st, j.value("reason", ""),
                         j.at("ended_wall_ns").get<std::int64_t>());
    ++out.finish;
  } else {
    throw StoreError("unknown record kind '" + kind + "'");
  }
}

}  // namespace

std::error_code write_recovery_file(const std::string& path, const std::vector<std::string>& lines) {
  const std::filesystem::path target(path);
  const std::string tmp = path + ".tmp";
  std::string data;
  for (const auto& l : lines) data += l + '\n';
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
  if (fd < 0) return last_error();
  std::error_code ec = write_all(fd, data);
  if (!ec && ::fsync(fd) != 0) ec = last_error();
  if (::close(fd) != 0 && !ec) ec = last_error();
  if (!ec && ::rename(tmp.c_str(), path.c_str()) != 0) ec = last_error();
  if (ec) {
    ::unlink(tmp.c_str());
    return ec;
  }
  return fsync_dir(target.parent_path());
}

RecoveryImport import_recovery_file(SQLite::Database& db, const std::string& path, const std::string& operator_name) {
  std::ifstream in(path);
  if (!in) throw StoreError("cannot read recovery file " + path);
  RecoveryImport out;
  SQLite::Transaction tx(db, SQLite::TransactionBehavior::IMMEDIATE);
  detail::SampleInserter ins(db);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    try {
      import_record(db, ins, nlohmann::json::parse(line), operator_name, out);
    } catch (const nlohmann::json::exception& e) {
      throw StoreError(path + ":" + std::to_string(n) + ": " + e.what());
    } catch (const StoreError& e) {
      throw StoreError(path + ":" + std::to_string(n) + ": " + e.what());
    }
  }
  tx.commit();
  return out;
}

}  // namespace rig::db
