// Trial export: data CSV + metadata CSV (see export.hpp for the layout and why).
#include "rig/db/export.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "rig/common/alignment.hpp"
#include "rig/common/csv.hpp"
#include "rig/common/text.hpp"
#include "rig/common/time.hpp"

namespace rig::db {

std::string meta_path_for(const std::string& data_csv) {
  const std::string ext = ".csv";
  if (data_csv.size() > ext.size() && data_csv.compare(data_csv.size() - ext.size(), ext.size(), ext) == 0)
    return data_csv.substr(0, data_csv.size() - ext.size()) + ".meta.csv";
  return data_csv + ".meta.csv";
}

namespace {
namespace fs = std::filesystem;

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw std::runtime_error("export: " + path + ": " + why);
}

// The database (and its journal files) is never an export destination, even with --force:
// `rig export 3 --csv soilrig.db` would destroy every trial.
void refuse_database(const std::string& path, const std::string& db_path) {
  std::error_code ec;
  const auto dest = fs::weakly_canonical(fs::absolute(path), ec);
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    const std::string db = db_path + suffix;
    std::error_code ec2, ec3;
    if (dest == fs::weakly_canonical(fs::absolute(db), ec2) || fs::equivalent(path, db, ec3))
      refuse(path, "is the database file " + db + ": choose another --csv file");
  }
}

// A symbolic link at the destination is refused (lstat, not stat: a link planted at the
// export path must not redirect the write); an existing file only replaced with --force.
// A missing folder is not created: a typo in it ("/nonexistent/dir/x.csv") must not make
// a new tree of folders and succeed; the folder named is the one that is not there.
void check_destination(const std::string& path, const std::string& db_path, bool force) {
  refuse_database(path, db_path);
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    refuse(path, (fs::exists(parent, ec) ? "folder " + parent.string() + " is not a folder"
                                         : "folder " + parent.string() + " does not exist") +
                     ": create it first, or choose another file");
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;  // does not exist: fine
  if (S_ISLNK(st.st_mode)) refuse(path, "is a symbolic link: refusing to write through it");
  if (!S_ISREG(st.st_mode)) refuse(path, "exists and is not a regular file");
  if (!force) refuse(path, "exists: use --force to replace it");
}

// Written to a temporary file in the destination's directory, fsync'ed, then renamed over
// the destination: a reader (or a crash) sees the old file or the whole new one, never a
// half-written export. rename() replaces a link itself, never what it points to.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path) : path_(std::move(path)) {
    std::string tmpl = path_ + ".tmp-XXXXXX";
    const int fd = ::mkstemp(tmpl.data());
    if (fd < 0) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
    tmp_ = tmpl;
    const mode_t mask = ::umask(0);  // mkstemp makes 0600; an export gets the usual 0666 & ~umask
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    ::close(fd);
    os_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!os_) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  }
  AtomicFile(const AtomicFile&) = delete;
  ~AtomicFile() {
    if (committed_) return;
    os_.close();
    ::unlink(tmp_.c_str());
  }
  std::ostream& stream() { return os_; }
  void commit() {
    os_.flush();
    const bool ok = static_cast<bool>(os_);
    os_.close();
    if (!ok || !fsync_path(tmp_)) throw std::runtime_error("error writing " + path_);
    if (::rename(tmp_.c_str(), path_.c_str()) != 0)
      throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
    committed_ = true;
    const auto parent = fs::path(path_).parent_path();
    fsync_path(parent.empty() ? "." : parent.string());  // the rename itself is durable
  }

 private:
  static bool fsync_path(const std::string& p) {
    const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    const bool ok = ::fsync(fd) == 0;
    ::close(fd);
    return ok;
  }
  std::string path_, tmp_;
  std::ofstream os_;
  bool committed_ = false;
};

std::string num(double v, int precision = 6) { return common::csv_number(v, precision); }
// Stored text as a cell: formula-neutralised, and control characters (a record stored before
// input was checked) written as visible escapes, not raw bytes a viewer would act on.
std::string txt(const std::string& s) { return common::csv_text(common::escape_controls(s)); }

// One row per force sample: time from contact, depth below contact (from the stand travel
// at that instant), the indicator flags, and the phase the runner was in.
std::size_t write_data_csv(const common::RawTrialData& raw, double contact, std::ostream& os) {
  common::CsvWriter w(os);
  w.row({"t_s", "displacement_mm", "force_n", "phase", "wall_time_iso8601", "travel_mm", "stable",
         "overload", "net", "seq", "mono_ns"});
  std::size_t ev = 0, rows = 0;
  // A frame read just before the trial's start is stamped before its first phase event, but
  // the runner took it in that first phase (zeroing, or the approach): it is labelled so.
  std::string phase = raw.phases.empty() ? "" : std::string(common::to_string(raw.phases.front().phase));
  for (std::size_t i = 0; i < raw.force.size(); ++i) {
    const auto& f = raw.force[i];
    while (ev < raw.phases.size() && raw.phases[ev].mono_ns <= f.mono_ns)
      phase = std::string(common::to_string(raw.phases[ev++].phase));
    const double travel = common::travel_at(raw.position, f.mono_ns);
    w.row({num(static_cast<double>(f.mono_ns - raw.t0_mono_ns) * 1e-9, 9), num(contact - travel, 6),
           num(f.force_n, 6), txt(phase), common::iso8601_utc_from_ns(f.wall_ns), num(travel, 6),
           f.stable ? "1" : "0", f.overload ? "1" : "0", f.net ? "1" : "0", std::to_string(i),
           std::to_string(f.mono_ns)});
    ++rows;
  }
  return rows;
}

// key,value rows: the trial, its specimen and method, and the results recomputed from
// the raw samples.
void write_meta_csv(Store& store, const TrialRecord& t, const common::TrialResults& results,
                    const ExportPaths& out, std::ostream& os) {
  common::CsvWriter w(os);
  w.row({"key", "value"});
  auto kv = [&](const std::string& k, const std::string& v) { w.row({k, v}); };
  kv("data_file", txt(out.data_csv == "-" ? "(standard output)" : out.data_csv));
  kv("trial_id", std::to_string(t.id));
  kv("status", std::string(to_string(t.status)));
  kv("abort_reason", txt(t.abort_reason));
  kv("started_iso8601", t.started_at);
  kv("ended_iso8601", t.ended_at);
  kv("operator", txt(t.operator_name));
  kv("os_user", txt(t.os_user));
  kv("build_id", txt(t.build_id));
  kv("instrument_settings_json", txt(t.instrument_settings_json));
  kv("contact_travel_mm", t.contact_travel_mm ? num(*t.contact_travel_mm) : "");
  kv("t0_mono_ns", t.t0_mono_ns ? std::to_string(*t.t0_mono_ns) : "");
  kv("n_force_samples", std::to_string(t.n_force));
  kv("n_position_samples", std::to_string(t.n_position));
  kv("n_phase_events", std::to_string(t.n_phase));
  if (auto s = store.specimen(t.specimen_id)) {
    const auto& sp = s->specimen;
    kv("specimen_id", std::to_string(s->id));
    kv("specimen_label", txt(sp.label));
    kv("texture", txt(sp.texture));
    kv("sand_pct", num(sp.sand_pct));
    kv("silt_pct", num(sp.silt_pct));
    kv("clay_pct", num(sp.clay_pct));
    kv("plastic_limit_pct", num(sp.plastic_limit_pct));
    kv("liquid_limit_pct", num(sp.liquid_limit_pct));
    kv("water_content_pct", num(sp.water_content_pct));
    kv("dry_mass_g", num(sp.dry_mass_g));
    kv("water_mass_g", num(sp.water_mass_g));
    kv("container_diameter_mm", num(sp.container.diameter_mm));
    kv("container_height_mm", num(sp.container.height_mm));
    kv("height_mm", num(sp.height_mm));
    kv("dry_bulk_density_g_cm3", num(s->dry_bulk_density_g_cm3(), 4));
    kv("wet_bulk_density_g_cm3", num(s->wet_bulk_density_g_cm3(), 4));
    kv("specimen_notes", txt(sp.notes));
  }
  if (auto m = store.method(t.method_id)) {
    kv("method", txt(m->method.name));
    kv("method_version", std::to_string(m->method.version));
    kv("penetration_speed_mm_min", num(m->method.penetration_speed_mm_min));
    kv("extraction_speed_mm_min", num(m->method.extraction_speed_mm_min));
    kv("penetration_depth_mm", num(m->method.penetration_depth_mm));
    kv("method_json", txt(m->json));
  }
  kv("results_algorithm_version", std::to_string(kResultsAlgorithmVersion));
  // A phase that did not happen (an aborted trial) has no peak and no work: an empty cell, not 0.
  const bool pen = results.has_penetration, ext = results.has_extraction;
  kv("compressive_n", pen ? num(results.compressive_n) : "");
  kv("compressive_at_mm", pen ? num(results.compressive_at_mm) : "");
  kv("adhesive_n", ext ? num(results.adhesive_n) : "");
  kv("adhesive_at_mm", ext ? num(results.adhesive_at_mm) : "");
  kv("penetration_work_j", pen ? num(results.penetration_work_j) : "");
  kv("extraction_work_j", ext ? num(results.extraction_work_j) : "");
  // Excluded from the statistics (schema v4): empty when the trial counts.
  kv("excluded_reason", t.exclusion ? txt(t.exclusion->reason) : "");
  kv("excluded_by", t.exclusion ? txt(t.exclusion->caller.user) : "");
  kv("excluded_iso8601", t.exclusion ? t.exclusion->at : "");
  kv("exported_iso8601", common::iso8601_utc_from_ns(common::unix_ns_now()));
  kv("columns", "t_s: s from contact; displacement_mm: depth below contact; force_n: compression +; "
                "travel_mm: stand travel (up +); stable/overload/net: indicator flags 0/1");
}

void audit_export(Store& store, Id trial, const ExportPaths& out) {
  if (store.database().read_only()) return;
  nlohmann::json d = {{"trial_id", trial}, {"data_csv", out.data_csv}, {"meta_csv", out.meta_csv}, {"rows", out.rows}};
  store.audit("export.written", d.dump(), trial);
}

}  // namespace

ExportPaths export_trial_csv(Store& store, Id trial, const std::string& data_csv, const ExportOptions& options) {
  const auto t = store.trial(trial);
  if (!t) throw StoreError("no trial " + std::to_string(trial));
  ExportPaths out{data_csv, options.meta_csv.empty() ? meta_path_for(data_csv) : options.meta_csv, 0};
  if (out.meta_csv == out.data_csv) refuse(out.meta_csv, "the metadata file must not be the data file");
  // Both destinations are checked before either is written.
  check_destination(out.data_csv, store.database().path(), options.force);
  check_destination(out.meta_csv, store.database().path(), options.force);
  const auto raw = store.load_raw(trial);
  const auto results = common::analyse(common::align(raw));

  AtomicFile data(out.data_csv), meta(out.meta_csv);
  out.rows = write_data_csv(raw, t->contact_travel_mm.value_or(raw.contact_travel_mm), data.stream());
  write_meta_csv(store, *t, results, out, meta.stream());
  data.commit();
  meta.commit();
  audit_export(store, trial, out);
  return out;
}

ExportPaths export_trial_csv(Store& store, Id trial, std::ostream& data, const ExportOptions& options) {
  const auto t = store.trial(trial);
  if (!t) throw StoreError("no trial " + std::to_string(trial));
  ExportPaths out{"-", options.meta_csv, 0};
  if (!out.meta_csv.empty()) check_destination(out.meta_csv, store.database().path(), options.force);
  const auto raw = store.load_raw(trial);
  const auto results = common::analyse(common::align(raw));

  std::optional<AtomicFile> meta;
  if (!out.meta_csv.empty()) meta.emplace(out.meta_csv);
  out.rows = write_data_csv(raw, t->contact_travel_mm.value_or(raw.contact_travel_mm), data);
  data.flush();
  if (!data) throw std::runtime_error("export: error writing the samples to the output stream");
  if (meta) {
    write_meta_csv(store, *t, results, out, meta->stream());
    meta->commit();
  }
  audit_export(store, trial, out);
  return out;
}

}  // namespace rig::db
