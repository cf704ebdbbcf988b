#pragma once
// Recovery files: what the SampleWriter could not commit, as JSON lines, one record per
// line with its trial id, kind ("force", "position", "phase", "contact", "finish") and,
// for the raw samples, the seq the record gets in the database. Written durably (a
// temporary file, fsync, rename over the target, fsync of the directory), so a file
// that exists is complete. Imported in one transaction, idempotent by (trial, seq): a
// sample already stored (committed by the writer after the dump, or by an earlier
// import) is skipped, a finish record only ends a trial that is still running.
#include <cstddef>
#include <string>
#include <system_error>
#include <vector>

#include "rig/db/records.hpp"

namespace SQLite { class Database; }

namespace rig::db {

// Writes lines (each without its newline) to path durably, replacing any file there.
// On failure (ENOSPC, EROFS, ...) path is untouched and the temporary file removed.
std::error_code write_recovery_file(const std::string& path, const std::vector<std::string>& lines);

struct RecoveryImport {
  std::size_t force = 0, position = 0, phase = 0, contact = 0, finish = 0;
  std::size_t already_stored = 0;  // records skipped: stored before (by the writer or an earlier import)
  std::size_t unknown_trial = 0;   // records for a trial the database does not have (skipped)
};

// Imports one recovery file into db, all of it or nothing (one IMMEDIATE transaction).
// Throws StoreError naming the file and line on a malformed line, SQLite::Exception on a
// storage error. operator_name goes into the audit entry of a finished trial.
RecoveryImport import_recovery_file(SQLite::Database& db, const std::string& path,
                                    const std::string& operator_name = "recovery");

}  // namespace rig::db
