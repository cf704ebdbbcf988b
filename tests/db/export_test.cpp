// export_trial_csv: RFC 4180 data file with units in the column names and ISO 8601 times,
// a key,value metadata file beside it, and an audit entry.
#include "rig/db/export.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>

#include "synthetic_trial.hpp"
#include "rig/common/reference.hpp"
#include "rig/test/files.hpp"
#include "rig/test/temp_dir.hpp"
#include "rig/common/csv.hpp"

namespace rig::db {
namespace {

class ExportTest : public test::TempDirTest {};

TEST_F(ExportTest, DataAndMetadataFiles) {
  auto store = Store::open(path("e.db"));
  auto sp = common::reference_specimen("sandy loam", 10);
  sp.notes = "sieved, 2 mm; \"dry\" bag";  // a quote and a comma: must be quoted per RFC 4180
  const Id t = store.begin_trial(test::start(store.add_specimen(sp), store.ensure_method(*common::find_builtin_method("paper-500"))));
  const auto syn = test::synthetic_trial();
  store.append_force(t, syn.raw.force);
  store.append_position(t, syn.raw.position);
  store.append_phases(t, syn.raw.phases);
  store.set_contact(t, syn.raw.contact_travel_mm, syn.raw.t0_mono_ns);
  store.complete_trial(t);

  const auto out = export_trial_csv(store, t, path("trial-1.csv"));
  EXPECT_EQ(out.meta_csv, path("trial-1.meta.csv"));
  EXPECT_EQ(out.rows, syn.raw.force.size());
  const std::string text = test::read_file(out.data_csv);
  EXPECT_NE(text.find("\r\n"), std::string::npos);  // RFC 4180 records end in CRLF
  const auto rows = common::parse_csv(text);
  ASSERT_EQ(rows.size(), syn.raw.force.size() + 1);
  const std::vector<std::string> header = {"t_s", "displacement_mm", "force_n", "phase", "wall_time_iso8601",
                                           "travel_mm", "stable", "overload", "net", "seq", "mono_ns"};
  EXPECT_EQ(rows[0], header);
  // Row 301 is the last penetration sample: 3 s after contact, 30 mm deep, 60 N.
  const auto& r = rows[301];
  EXPECT_NEAR(std::stod(r[0]), 3.0, 1e-9);
  EXPECT_NEAR(std::stod(r[1]), 30.0, 1e-6);
  EXPECT_NEAR(std::stod(r[2]), 60.0, 1e-6);
  EXPECT_EQ(r[3], "penetration");
  EXPECT_EQ(r[4].size(), 24u);
  EXPECT_EQ(r[4][10], 'T');
  EXPECT_EQ(r[4].back(), 'Z');
  EXPECT_EQ(rows[302][3], "extraction");

  std::map<std::string, std::string> meta;
  const auto mrows = common::parse_csv(test::read_file(out.meta_csv));
  EXPECT_EQ(mrows[0], (std::vector<std::string>{"key", "value"}));
  for (const auto& m : mrows) {
    ASSERT_EQ(m.size(), 2u);
    meta[m[0]] = m[1];
  }
  EXPECT_EQ(meta["trial_id"], std::to_string(t));
  EXPECT_EQ(meta["status"], "completed");
  EXPECT_EQ(meta["texture"], "sandy loam");
  EXPECT_EQ(meta["specimen_notes"], sp.notes);
  EXPECT_EQ(meta["method"], "paper-500");
  EXPECT_NEAR(std::stod(meta["compressive_n"]), 60.0, 1e-6);
  EXPECT_NEAR(std::stod(meta["adhesive_n"]), 1.5, 1e-6);
  EXPECT_EQ(store.audit_log().back().action, "export.written");
  // An unwritable path (a directory in its place) is an error; a missing folder too
  // (AMissingFolderIsRefusedAndNamed).
  std::filesystem::create_directories(path("taken.csv"));
  EXPECT_THROW(export_trial_csv(store, t, path("taken.csv")), std::runtime_error);
}

// A stored completed trial with the given specimen label and operator (text a spreadsheet
// would run as a formula if it began with = + - @).
Id trial_with_text(Store& store, const std::string& label, const std::string& operator_name) {
  auto sp = common::reference_specimen("sandy loam", 10);
  sp.label = label;
  auto start = test::start(store.add_specimen(sp), store.ensure_method(*common::find_builtin_method("paper-500")));
  start.operator_name = operator_name;
  const Id t = store.begin_trial(start);
  const auto syn = test::synthetic_trial();
  store.append_force(t, syn.raw.force);
  store.append_position(t, syn.raw.position);
  store.append_phases(t, syn.raw.phases);
  store.set_contact(t, syn.raw.contact_travel_mm, syn.raw.t0_mono_ns);
  store.complete_trial(t);
  return t;
}

std::map<std::string, std::string> meta_of(const std::string& file) {
  std::map<std::string, std::string> meta;
  for (const auto& m : common::parse_csv(test::read_file(file)))
    if (m.size() == 2) meta[m[0]] = m[1];
  return meta;
}

// OWASP CSV injection: text fields starting with = + - @ TAB CR get a leading quote;
// numbers (a negative force) stay numbers.
TEST_F(ExportTest, FormulaTextIsNeutralisedNumbersAreNot) {
  auto store = Store::open(path("e.db"));
  const Id t = trial_with_text(store, "=HYPERLINK(\"http://x\",\"y\")", "@SUM(A1)");
  const auto out = export_trial_csv(store, t, path("t.csv"));
  auto meta = meta_of(out.meta_csv);
  EXPECT_EQ(meta["specimen_label"], "'=HYPERLINK(\"http://x\",\"y\")");
  EXPECT_EQ(meta["operator"], "'@SUM(A1)");
  EXPECT_EQ(meta["texture"], "sandy loam");  // plain text unchanged
  const auto rows = common::parse_csv(test::read_file(out.data_csv));
  bool negative_force = false;
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i][2].rfind('-', 0) == 0) {
      negative_force = true;
      EXPECT_LT(std::stod(rows[i][2]), 0.0) << rows[i][2];
    }
  EXPECT_TRUE(negative_force);  // the extraction's tensile forces are written as numbers
  EXPECT_EQ(common::csv_text("-1.25"), "'-1.25");  // as text it would be neutralised
  for (const char* s : {"+x", "-x", "@x", "\tx", "\rx"}) EXPECT_EQ(common::csv_text(s), std::string("'") + s);
}

// An aborted trial's phases that did not happen have no results: empty cells, not 0. One
// aborted during the penetration has a compressive peak and no adhesive one; one aborted
// before it has neither. An exclusion is in the metadata too.
TEST_F(ExportTest, ResultsOfAPhaseThatDidNotHappenAreEmptyCells) {
  auto store = Store::open(path("e.db"));
  const Id sp = store.add_specimen(common::reference_specimen("sandy loam", 10));
  const Id m = store.ensure_method(*common::find_builtin_method("paper-500"));
  auto aborted_after = [&](std::size_t n_force, std::size_t n_phases) {
    const Id t = store.begin_trial(test::start(sp, m));
    test::store_raw(store, t, test::cut(test::synthetic_trial().raw, n_force, n_phases));
    store.abort_trial(t, "rig abort");
    return t;
  };
  const Id in_penetration = aborted_after(150, 2), before_penetration = aborted_after(0, 1);
  store.exclude_trial(in_penetration, "aborted by hand");
  auto meta = meta_of(export_trial_csv(store, in_penetration, path("a.csv")).meta_csv);
  EXPECT_NEAR(std::stod(meta.at("compressive_n")), 2.0 * 30.0 * 149 / 300, 1e-6);
  EXPECT_FALSE(meta.at("penetration_work_j").empty());
  for (const char* k : {"adhesive_n", "adhesive_at_mm", "extraction_work_j"}) EXPECT_EQ(meta.at(k), "") << k;
  EXPECT_EQ(meta.at("excluded_reason"), "aborted by hand");
  EXPECT_FALSE(meta.at("excluded_iso8601").empty());
  meta = meta_of(export_trial_csv(store, before_penetration, path("b.csv")).meta_csv);
  for (const char* k : {"compressive_n", "compressive_at_mm", "adhesive_n", "adhesive_at_mm", "penetration_work_j",
                        "extraction_work_j", "excluded_reason"})
    EXPECT_EQ(meta.at(k), "") << k;
}

std::string error_of_export(Store& store, Id t, const std::string& file, ExportOptions o = {}) {
  try {
    export_trial_csv(store, t, file, o);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST_F(ExportTest, ExistingFileIsReplacedOnlyWithForce) {
  auto store = Store::open(path("e.db"));
  const Id t = trial_with_text(store, "s", "o");
  test::write_file(path("old.csv"), "keep me");
  auto e = error_of_export(store, t, path("old.csv"));
  EXPECT_NE(e.find("--force"), std::string::npos) << e;
  EXPECT_EQ(test::read_file(path("old.csv")), "keep me");
  EXPECT_FALSE(std::filesystem::exists(path("old.meta.csv")));  // nothing half-written
  const auto out = export_trial_csv(store, t, path("old.csv"), ExportOptions{.force = true});
  EXPECT_EQ(test::read_file(out.data_csv).rfind("t_s,", 0), 0u);
  // An existing metadata file alone is refused too.
  test::write_file(path("m.meta.csv"), "keep me");
  e = error_of_export(store, t, path("m.csv"));
  EXPECT_NE(e.find("m.meta.csv"), std::string::npos) << e;
  EXPECT_FALSE(std::filesystem::exists(path("m.csv")));
  // No temporary file is left beside the exports.
  for (const auto& f : std::filesystem::directory_iterator(path("")))
    EXPECT_EQ(f.path().filename().string().find(".tmp"), std::string::npos) << f.path();
}

TEST_F(ExportTest, SymlinkAtTheDestinationIsRefusedEvenWithForce) {
  auto store = Store::open(path("e.db"));
  const Id t = trial_with_text(store, "s", "o");
  test::write_file(path("victim"), "precious");
  std::filesystem::create_symlink(path("victim"), path("link.csv"));
  for (bool force : {false, true}) {
    const auto e = error_of_export(store, t, path("link.csv"), ExportOptions{.force = force});
    EXPECT_NE(e.find("symbolic link"), std::string::npos) << e;
  }
  EXPECT_EQ(test::read_file(path("victim")), "precious");
}

TEST_F(ExportTest, ExportOntoTheDatabaseIsRefused) {
  auto store = Store::open(path("e.db"));
  const Id t = trial_with_text(store, "s", "o");
  for (const auto& target : {path("e.db"), path("./e.db"), path("e.db-wal")}) {
    const auto e = error_of_export(store, t, target, ExportOptions{.force = true});
    EXPECT_NE(e.find("database"), std::string::npos) << target << ": " << e;
  }
  // The database still opens and holds the trial.
  EXPECT_TRUE(Store::open(path("e.db")).trial(t).has_value());
}


// A missing folder is not created (a typo in it made a new tree and exited 0): refused,
// naming the folder, nothing written.
TEST_F(ExportTest, AMissingFolderIsRefusedAndNamed) {
  auto store = Store::open(path("e.db"));
  const Id t = trial_with_text(store, "s", "o");
  const std::string target = path("nonexistent/dir/x.csv");
  const auto e = error_of_export(store, t, target);
  EXPECT_NE(e.find("folder " + path("nonexistent/dir") + " does not exist"), std::string::npos) << e;
  EXPECT_FALSE(std::filesystem::exists(path("nonexistent")));
  test::write_file(path("plain"), "a file");
  EXPECT_NE(error_of_export(store, t, path("plain/x.csv")).find("is not a folder"), std::string::npos);
  // A missing folder for the metadata alone is refused before the data file is written.
  EXPECT_NE(error_of_export(store, t, path("ok.csv"), ExportOptions{.meta_csv = path("none/m.csv")})
                .find("folder " + path("none") + " does not exist"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path("ok.csv")));
}

// To a stream (rig export --csv -): the samples' table alone, the metadata in its own file
// if one is named, else nowhere; audited either way.
TEST_F(ExportTest, SamplesToAStreamMetadataToItsOwnFileOrNowhere) {
  auto store = Store::open(path("e.db"));
  const Id t = trial_with_text(store, "s", "o");
  std::ostringstream os;
  auto out = export_trial_csv(store, t, os);
  EXPECT_EQ(out.data_csv, "-");
  EXPECT_EQ(out.meta_csv, "");
  const auto rows = common::parse_csv(os.str());
  EXPECT_EQ(rows.size(), out.rows + 1);
  EXPECT_EQ(rows[0][0], "t_s");
  EXPECT_EQ(test::read_file(export_trial_csv(store, t, path("f.csv")).data_csv), os.str());  // the same table
  std::ostringstream os2;
  out = export_trial_csv(store, t, os2, ExportOptions{.meta_csv = path("m.csv")});
  EXPECT_EQ(out.meta_csv, path("m.csv"));
  EXPECT_EQ(meta_of(path("m.csv"))["data_file"], "(standard output)");
  EXPECT_EQ(meta_of(path("m.csv"))["trial_id"], std::to_string(t));
  int audited = 0;
  for (const auto& e : store.audit_log(0)) audited += e.action == "export.written";
  EXPECT_EQ(audited, 3);
}

// A record stored before input was checked (an operator with ESC, CR, LF) is written with
// the control characters as visible escapes, not raw bytes.
TEST_F(ExportTest, ControlCharactersOfStoredTextAreEscapedInTheMetadata) {
  auto store = Store::open(path("e.db"));
  const Id t = trial_with_text(store, "s", "kim\x1b[2J\r\ntrial 9: completed");
  const auto meta = meta_of(export_trial_csv(store, t, path("t.csv")).meta_csv);
  EXPECT_EQ(meta.at("operator"), "kim\\e[2J\\r\\ntrial 9: completed");
  EXPECT_EQ(test::read_file(path("t.meta.csv")).find('\x1b'), std::string::npos);
}

}  // namespace
}  // namespace rig::db
