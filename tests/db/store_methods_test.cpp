// Store: custom methods numbered by version (rig method add|copy).
#include <gtest/gtest.h>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "rig/common/reference.hpp"
#include "rig/db/store.hpp"
#include "rig/test/temp_dir.hpp"
#include "synthetic_trial.hpp"

namespace rig::db {
namespace {

class StoreMethodsTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    store_ = std::make_unique<Store>(Store::open(path("s.db")));
    store_->set_operator("kim");
  }
  static common::TestMethod slow() {
    auto m = *common::find_builtin_method("paper-500");
    m.name = "slow-100";
    m.description = "100 mm/min to 5 mm";
    m.penetration_speed_mm_min = 100;
    m.penetration_depth_mm = 5;
    m.extraction_speed_mm_min = 20;
    return m;
  }
  Store& s() { return *store_; }
  std::unique_ptr<Store> store_;
};

TEST_F(StoreMethodsTest, SameContentAddsNoVersionChangedContentAddsTheNext) {
  const auto v1 = s().add_method_version(slow());
  EXPECT_TRUE(v1.created);
  EXPECT_EQ(v1.record.method.version, 1);
  auto again = slow();
  again.version = 9;  // the file's version is not the database's
  const auto same = s().add_method_version(again);
  EXPECT_FALSE(same.created);
  EXPECT_EQ(same.record.id, v1.record.id);
  auto held = slow();
  held.hold_s = 5;
  const auto v2 = s().add_method_version(held);
  EXPECT_TRUE(v2.created);
  EXPECT_EQ(v2.record.method.version, 2);
  EXPECT_EQ(s().find_method("slow-100")->method.version, 2);  // what rigd runs for "slow-100"
  EXPECT_DOUBLE_EQ(s().find_method("slow-100", 1)->method.hold_s, 0.0);
  // Back to v1's content: compared with the latest (v2), so a v3.
  EXPECT_EQ(s().add_method_version(slow()).record.method.version, 3);
  EXPECT_EQ(s().list_methods().size(), 3u);
}

TEST_F(StoreMethodsTest, BuiltInNamesCannotBeRedefined) {
  auto m = *common::find_builtin_method("paper-500");
  m.hold_s = 5;
  try {
    s().add_method_version(m);
    FAIL() << "paper-500 redefined";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("built in"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(s().list_methods().empty());
}

TEST_F(StoreMethodsTest, InvalidMethodIsRefusedBeforeInsert) {
  auto m = slow();
  m.penetration_speed_mm_min = 2000;  // beyond the ESM303's 1100 mm/min
  EXPECT_THROW(s().add_method_version(m), StoreError);
  EXPECT_TRUE(s().list_methods().empty());
}

TEST_F(StoreMethodsTest, AddedVersionsAreAuditedWithTheCallerAndCountTheirTrials) {
  const auto v1 = s().add_method_version(slow());
  auto held = slow();
  held.hold_s = 5;
  s().add_method_version(held);
  s().add_method_version(held);  // unchanged: not audited
  std::vector<AuditEntry> added;
  for (const auto& a : s().audit_log())
    if (a.action == "method.added") added.push_back(a);
  ASSERT_EQ(added.size(), 2u);
  EXPECT_EQ(added[1].operator_name, "kim");
  EXPECT_EQ(added[1].caller.uid, static_cast<std::int64_t>(geteuid()));
  EXPECT_EQ(nlohmann::json::parse(added[1].details_json).value("version", 0), 2);

  EXPECT_EQ(s().trial_count_of_method(v1.record.id), 0);
  const Id spec = s().add_specimen(common::reference_specimen("sandy loam", 10));
  s().begin_trial(test::start(spec, v1.record.id, "{}"));
  EXPECT_EQ(s().trial_count_of_method(v1.record.id), 1);
}

// The load cell's 981 N capacity (paper Table 2): a method may not ask for more than 90 % of
// it; the refusal names both values (validate() alone accepts up to the 1471 N overload).
TEST_F(StoreMethodsTest, ForceLimitAboveTheLoadCellsLimitIsRefusedNamingBoth) {
  auto m = slow();
  m.force_limit_n = 1400;
  try {
    s().add_method_version(m);
    FAIL() << "force_limit_n 1400 N stored";
  } catch (const StoreError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("1400.0 N"), std::string::npos) << what;
    EXPECT_NE(what.find("882.6 N"), std::string::npos) << what;
  }
  EXPECT_TRUE(s().list_methods().empty());
  m.force_limit_n = 882.5;
  EXPECT_TRUE(s().add_method_version(m).created);
}

}  // namespace
}  // namespace rig::db
