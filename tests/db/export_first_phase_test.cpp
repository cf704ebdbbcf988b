// The phase column of a trial's data CSV from its first row: a frame read just before the
// trial started is stamped before the first phase event, and was taken in that phase.
#include <gtest/gtest.h>

#include "rig/common/csv.hpp"
#include "rig/common/reference.hpp"
#include "rig/db/export.hpp"
#include "rig/test/files.hpp"
#include "rig/test/temp_dir.hpp"
#include "synthetic_trial.hpp"

namespace rig::db {
namespace {

class ExportPhaseTest : public test::TempDirTest {};

TEST_F(ExportPhaseTest, AFrameStampedBeforeTheFirstPhaseEventCarriesThatPhase) {
  auto store = Store::open(path("e.db"));
  const Id t = store.begin_trial(test::start(store.add_specimen(common::reference_specimen("loam", 20)),
                                             store.ensure_method(*common::find_builtin_method("paper-500"))));
  auto raw = test::synthetic_trial().raw;
  // As rigd stores it: zeroing from the start, the first frame 3 ms before it.
  const std::int64_t start = raw.phases.front().mono_ns;
  raw.phases.insert(raw.phases.begin(), {start - 20'000'000, common::Phase::zeroing});
  raw.force.insert(raw.force.begin(), {start - 23'000'000, start - 23'000'000 + 7, 0.01, true, false, false});
  raw.position.insert(raw.position.begin(), {start - 23'000'000, start - 23'000'000 + 7, raw.contact_travel_mm + 5});
  test::store_raw(store, t, raw);
  store.complete_trial(t);

  const auto out = export_trial_csv(store, t, path("trial.csv"));
  const auto rows = common::parse_csv(test::read_file(out.data_csv));
  ASSERT_GT(rows.size(), 2u);
  ASSERT_EQ(rows[0][3], "phase");
  EXPECT_EQ(rows[1][3], "zeroing");  // was "" before
  EXPECT_EQ(rows[2][3], "penetration");  // the synthetic trial's first sample is at the contact
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_FALSE(rows[i][3].empty()) << "row " << i;
}

}  // namespace
}  // namespace rig::db
