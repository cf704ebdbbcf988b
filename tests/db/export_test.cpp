// export_trial_csv: RFC 4180 data file with units in the column names and ISO 8601 times,
// a key,value metadata file beside it, and an audit entry.
#include "rig/db/export.hpp"

#include <gtest/gtest.h>

#include <map>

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
  // A missing directory is created; an unwritable path (a directory in its place) is an error.
  EXPECT_EQ(export_trial_csv(store, t, path("exports/x.csv")).rows, syn.raw.force.size());
  std::filesystem::create_directories(path("taken.csv"));
  EXPECT_THROW(export_trial_csv(store, t, path("taken.csv")), std::runtime_error);
}

}  // namespace
}  // namespace rig::db
