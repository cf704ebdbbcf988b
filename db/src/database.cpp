#include "rig/db/database.hpp"

#include <SQLiteCpp/Exception.h>
#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>
#include <spdlog/spdlog.h>
#include <sqlite3.h>

#include <filesystem>

#include "migrations.hpp"

namespace rig::db {

namespace {

// Writers wait this long for a lock held by another connection (the daemon's writer
// thread vs. a `rig` command) before SQLITE_BUSY.
constexpr int kBusyTimeoutMs = 5000;

[[noreturn]] void corrupt(const std::string& path, const std::string& why) {
  throw DatabaseError(DatabaseError::Kind::corrupt,
                      "database " + path + " is corrupt or not an SQLite database (" + why +
                          "): restore it from a backup or move it aside (a new one is "
                          "created in its place)");
}

void check_integrity(SQLite::Database& db, const std::string& path) {
  try {
    SQLite::Statement q(db, "PRAGMA quick_check");
    std::string first;
    int problems = 0;
    while (q.executeStep()) {
      const std::string line = q.getColumn(0).getString();
      if (line == "ok") continue;
      if (problems++ == 0) first = line;
    }
    if (problems > 0) corrupt(path, "quick_check: " + first);
  } catch (const SQLite::Exception& e) {
    corrupt(path, e.what());
  }
}

int pragma_int(SQLite::Database& db, const char* pragma) {
  return db.execAndGet(std::string("PRAGMA ") + pragma).getInt();
}

void migrate(SQLite::Database& db, int from) {
  const auto& steps = detail::migrations();
  for (int v = from + 1; v <= static_cast<int>(steps.size()); ++v) {
    // BEGIN IMMEDIATE: two processes opening a fresh file at once serialise here; the
    // second sees the new user_version and skips the step.
    SQLite::Transaction tx(db, SQLite::TransactionBehavior::IMMEDIATE);
    if (pragma_int(db, "user_version") >= v) continue;
    db.exec(std::string(steps[static_cast<std::size_t>(v - 1)]));
    db.exec("PRAGMA user_version = " + std::to_string(v));
    tx.commit();
    spdlog::info("database: migrated schema to v{}", v);
  }
}

}  // namespace

int schema_version_supported() { return static_cast<int>(detail::migrations().size()); }

Database::Database(std::unique_ptr<SQLite::Database> db, std::string path, OpenMode mode)
    : db_(std::move(db)), path_(std::move(path)), mode_(mode) {}

Database::~Database() = default;

namespace {

namespace fs = std::filesystem;

// A read-only opener needs the file; a writer gets a missing directory created.
void prepare_path(const std::string& path, bool ro) {
  std::error_code ec;
  if (ro) {
    if (!fs::exists(path, ec))
      throw DatabaseError(DatabaseError::Kind::missing,
                          "no database at " + path +
                              " (check --db / RIG_DB, or create one with `rig specimen add`)");
    return;
  }
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::exists(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec)
      throw DatabaseError(DatabaseError::Kind::io, "cannot create the directory " + parent.string() +
                                                       " for database " + path + ": " + ec.message());
  }
}

// Refuses another application's SQLite file and a schema newer than this build; returns
// the file's schema version.
int check_identity(SQLite::Database& db, const std::string& path) {
  int app_id = 0, version = 0, objects = 0;
  try {
    app_id = pragma_int(db, "application_id");
    version = pragma_int(db, "user_version");
    objects = db.execAndGet("SELECT count(*) FROM sqlite_schema").getInt();
  } catch (const SQLite::Exception& e) {
    corrupt(path, e.what());
  }
  if ((app_id != 0 && app_id != kApplicationId) || (app_id == 0 && version == 0 && objects > 0))
    throw DatabaseError(DatabaseError::Kind::foreign,
                        "database " + path + " is an SQLite database of another application "
                        "(application_id " + std::to_string(app_id) +
                            "): point --db / the [storage] path at a SoilRig database, or move it aside");
  const int supported = schema_version_supported();
  if (version > supported)
    throw DatabaseError(DatabaseError::Kind::newer_schema,
                        "database " + path + ": database schema v" + std::to_string(version) +
                            " is newer than this SoilRig (v" + std::to_string(supported) +
                            "): upgrade SoilRig");
  return version;
}

// WAL, synchronous=NORMAL, foreign keys, and the migrations up to this build's schema.
void prepare_for_writing(SQLite::Database& db, const std::string& path, int version) {
  try {
    const std::string jm = db.execAndGet("PRAGMA journal_mode = WAL").getString();
    if (jm != "wal") spdlog::warn("database {}: journal_mode is '{}', not WAL", path, jm);
    db.exec("PRAGMA synchronous = NORMAL");
    db.exec("PRAGMA foreign_keys = ON");
    migrate(db, version);
  } catch (const SQLite::Exception& e) {
    const bool readonly = (e.getErrorCode() & 0xff) == SQLITE_READONLY;
    throw DatabaseError(DatabaseError::Kind::io,
                        "database " + path + ": cannot prepare it for use: " + e.what() +
                            (readonly ? " (the file or its directory is not writable by this user, or the "
                                        "filesystem is read-only: fix the permissions or use a read-only command)"
                                      : ""));
  }
}

}  // namespace

Database Database::open(const std::string& path, OpenMode mode) {
  const bool ro = mode == OpenMode::read_only;
  prepare_path(path, ro);
  std::unique_ptr<SQLite::Database> db;
  try {
    db = std::make_unique<SQLite::Database>(
        path, ro ? SQLite::OPEN_READONLY : (SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE), kBusyTimeoutMs);
  } catch (const SQLite::Exception& e) {
    throw DatabaseError(DatabaseError::Kind::io, "cannot open database " + path + ": " + e.what());
  }
  // quick_check reads every page (about 1 s per 100 MB): done where it matters, when a
  // writer (the daemon, a command that adds data) opens the file. Read-only openers only
  // get the header and schema check below; a corrupt page then fails their query.
  if (!ro) check_integrity(*db, path);
  const int version = check_identity(*db, path);
  if (ro) {
    const int supported = schema_version_supported();
    if (version < supported)
      throw DatabaseError(DatabaseError::Kind::older_schema,
                          "database " + path + ": schema v" + std::to_string(version) +
                              " is older than this SoilRig (v" + std::to_string(supported) +
                              "): open it read-write once (start rigd, or `rig specimen add`) to upgrade it");
    db->exec("PRAGMA foreign_keys = ON");
    return Database(std::move(db), path, mode);
  }
  prepare_for_writing(*db, path, version);
  return Database(std::move(db), path, mode);
}

int Database::schema_version() { return pragma_int(*db_, "user_version"); }

bool Database::checkpoint_full() {
  // One row: busy (1 if it could not complete), WAL frames, frames checkpointed.
  SQLite::Statement q(*db_, "PRAGMA wal_checkpoint(FULL)");
  return q.executeStep() && q.getColumn(0).getInt() == 0;
}

}  // namespace rig::db
