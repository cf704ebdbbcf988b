// Correcting records through the rig executable (RIG_EXE): `rig specimen edit`, `rig trial
// exclude|include`, and how `rig trials`, `rig show` and `rig series` show them; the values
// that were not measured (a phase that did not happen, the SD of one replicate) are "–" in
// text and null in JSON. The trials are made directly through db::Store.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <nlohmann/json.hpp>
#include <filesystem>
#include <sstream>
#include <utility>

#include "rig/common/reference.hpp"
#include "rig/db/store.hpp"
#include "rig/test/files.hpp"
#include "rig/test/temp_dir.hpp"
#include "synthetic_trial.hpp"

namespace rig {
namespace {

using db::Id;
using nlohmann::json;

struct Outcome {
  int rc = -1;
  std::string out, err;
};

class RigRecordsTest : public test::TempDirTest {
 protected:
  std::string db() const { return path("lab.db"); }
  Outcome rig(const std::string& args) {
    const std::string cmd = std::string("'") + RIG_EXE + "' --db '" + db() + "' " + args + " >'" + path("out") +
                            "' 2>'" + path("err") + "'";
    const int st = std::system(cmd.c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, test::read_file(path("out")), test::read_file(path("err"))};
  }
  // rig run in `dir` (a relative --csv lands there).
  Outcome rig_in(const std::string& dir, const std::string& args) {
    const std::string cmd = "cd '" + dir + "' && '" + std::string(RIG_EXE) + "' --db '" + db() + "' " + args + " >'" +
                            path("out") + "' 2>'" + path("err") + "'";
    const int st = std::system(cmd.c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, test::read_file(path("out")), test::read_file(path("err"))};
  }
  json rig_json(const std::string& args) {
    const Outcome r = rig(args);
    EXPECT_EQ(r.rc, 0) << args << ": " << r.err;
    return json::parse(r.out);
  }
  // A trial on specimen sp with the synthetic law's samples, cut after n_force samples
  // and n_phases phase events (0: all), then completed or aborted (or left running).
  Id trial(db::Store& s, Id sp, double k, double a, db::TrialStatus end, std::size_t n_force = 0,
           std::size_t n_phases = 0) {
    const Id m = s.ensure_method(*common::find_builtin_method("paper-500"));
    const Id t = s.begin_trial(test::start(sp, m));
    auto raw = test::synthetic_trial(k, a).raw;
    if (n_force || n_phases) raw = test::cut(std::move(raw), n_force, n_phases);
    test::store_raw(s, t, raw);
    if (end == db::TrialStatus::completed) s.complete_trial(t);
    if (end == db::TrialStatus::aborted) s.abort_trial(t, "rig abort");
    return t;
  }
  static std::string line_of(const std::string& text, const std::string& start) {
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);)
      if (l.rfind(start, 0) == 0) return l;
    return "";
  }
};

TEST_F(RigRecordsTest, AnExcludedTrialIsMarkedAndLeavesTheSeriesUntilIncludedAgain) {
  Id t1, t2, t3, running;
  {
    auto s = db::Store::open(db());
    const Id sp = s.add_specimen(common::reference_specimen("sandy loam", 10));
    t1 = trial(s, sp, 2.0, 1.0, db::TrialStatus::completed);
    t2 = trial(s, sp, 2.2, 1.5, db::TrialStatus::completed);
    t3 = trial(s, sp, 2.4, 2.0, db::TrialStatus::completed);
    running = trial(s, sp, 2.0, 1.0, db::TrialStatus::running);
  }
  const std::string id2 = std::to_string(t2);
  Outcome r = rig("trial exclude " + id2 + " --reason 'cone not seated'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string user = db::this_process_caller().user;
  EXPECT_EQ(r.out.rfind("trial " + id2 + " excluded: cone not seated, by " + user + ", ", 0), 0u) << r.out;

  r = rig("trials");
  EXPECT_NE(line_of(r.out, id2 + " ").find("excluded: cone not seated, by " + user), std::string::npos) << r.out;
  EXPECT_EQ(line_of(r.out, std::to_string(t1) + " ").find("excluded"), std::string::npos) << r.out;
  r = rig("show " + id2);
  EXPECT_EQ(r.out.rfind("trial " + id2 + ": completed, excluded: cone not seated, by " + user + ", ", 0), 0u) << r.out;
  EXPECT_EQ(rig_json("show " + id2 + " --json")["exclusion"]["reason"], "cone not seated");
  EXPECT_EQ(rig_json("show " + id2 + " --json")["excluded"], true);
  EXPECT_TRUE(rig_json("show " + std::to_string(t1) + " --json")["exclusion"].is_null());
  EXPECT_EQ(rig_json("show " + std::to_string(t1) + " --json")["excluded"], false);

  json series = rig_json("series --json");
  ASSERT_EQ(series.size(), 1u);
  EXPECT_EQ(series[0]["trials"], json({t1, t3}));
  EXPECT_EQ(series[0]["excluded_trials"], json({t2}));
  EXPECT_NEAR(series[0]["compressive_n"]["mean"].get<double>(), 66.0, 1e-9);
  EXPECT_NE(rig("series").out.find("trial " + id2 + " (sandy loam, 10 % water, paper-500 v1) excluded: cone not seated"),
            std::string::npos);

  // Refused: no reason (usage, exit 2), a running trial, a trial already excluded (exit 1).
  r = rig("trial exclude " + std::to_string(t1));
  EXPECT_EQ(r.rc, 2) << r.err;
  r = rig("trial exclude " + std::to_string(t1) + " --reason '  '");
  EXPECT_EQ(r.rc, 2) << r.err;
  r = rig("trial exclude " + std::to_string(running) + " --reason slipped");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("rig: "), std::string::npos);
  EXPECT_NE(r.err.find("is running"), std::string::npos) << r.err;
  EXPECT_EQ(rig("trial exclude " + id2 + " --reason again").rc, 1);

  r = rig("trial include " + id2 + " --reason 'seating fine on the video'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.rfind("trial " + id2 + " included again: seating fine on the video, by " + user, 0), 0u) << r.out;
  series = rig_json("series --json");
  EXPECT_EQ(series[0]["trials"], json({t1, t2, t3}));
  EXPECT_EQ(rig_json("show " + id2 + " --json")["excluded"], false);
  EXPECT_TRUE(rig_json("show " + id2 + " --json")["exclusion"].is_null());
  EXPECT_EQ(rig("trial include " + id2).rc, 1);  // not excluded

  // Both decisions are in the audit log with who asked and why.
  std::vector<std::string> seen;
  for (const auto& e : rig_json("audit --limit 0 --json"))
    if (e["action"] == "trial.excluded" || e["action"] == "trial.included") {
      EXPECT_EQ(e["caller_user"], user);
      EXPECT_EQ(e["trial_id"], t2);
      seen.push_back(e["action"].get<std::string>() + ":" + e["details"]["reason"].get<std::string>());
    }
  EXPECT_EQ(seen, (std::vector<std::string>{"trial.excluded:cone not seated", "trial.included:seating fine on the video"}));
}

TEST_F(RigRecordsTest, ResultsOfAPhaseThatDidNotHappenAreEmptyAndOneReplicateHasNoSd) {
  Id done, in_pen, before_pen;
  {
    auto s = db::Store::open(db());
    const Id sp = s.add_specimen(common::reference_specimen("sandy loam", 10));
    done = trial(s, sp, 2.0, 1.0, db::TrialStatus::completed);
    in_pen = trial(s, sp, 2.0, 1.0, db::TrialStatus::aborted, 150, 2);  // aborted in the penetration
    before_pen = trial(s, sp, 2.0, 1.0, db::TrialStatus::aborted, 0, 1);  // aborted in the approach
    s.compute_results(in_pen);  // stored results say the same as computed ones
  }
  const json all = rig_json("trials --json");
  ASSERT_EQ(all.size(), 3u);
  const json& a = all[1];
  EXPECT_TRUE(a["compressive_n"].is_number());
  EXPECT_TRUE(a["penetration_work_j"].is_number());
  for (const char* k : {"adhesive_n", "adhesive_at_mm", "extraction_work_j"}) EXPECT_TRUE(a[k].is_null()) << k;
  for (const char* k : {"compressive_n", "compressive_at_mm", "adhesive_n", "adhesive_at_mm", "penetration_work_j",
                        "extraction_work_j"})
    EXPECT_TRUE(all[2][k].is_null()) << k;

  const std::string text = rig("trials").out;
  const std::string l_before = line_of(text, std::to_string(before_pen) + " ");
  EXPECT_EQ(l_before.find("0.000"), std::string::npos) << l_before;
  // The columns stay aligned: "–" fills compressive_N's 15 columns like "60.000" does.
  EXPECT_NE(l_before.find("–" + std::string(14, ' ') + "–"), std::string::npos) << l_before;
  EXPECT_EQ(line_of(text, std::to_string(in_pen) + " ").find("0.000"), std::string::npos);
  const std::string show = rig("show " + std::to_string(in_pen)).out;
  EXPECT_NE(show.find("adhesive – N at – mm"), std::string::npos) << show;
  EXPECT_NE(show.find("extraction – J"), std::string::npos) << show;
  EXPECT_NE(rig("show " + std::to_string(before_pen)).out.find("compressive – N at – mm, adhesive – N at – mm"),
            std::string::npos);

  // One completed trial: n = 1, a mean but no SD and no CV.
  const json series = rig_json("series --json");
  ASSERT_EQ(series.size(), 1u);
  for (const char* f : {"compressive_n", "adhesive_n"}) {
    EXPECT_EQ(series[0][f]["n"], 1) << f;
    EXPECT_TRUE(series[0][f]["mean"].is_number()) << f;
    EXPECT_TRUE(series[0][f]["sd"].is_null()) << f;
    EXPECT_TRUE(series[0][f]["cv_pct"].is_null()) << f;
  }
  const std::string st = line_of(rig("series").out, "sandy loam");
  EXPECT_NE(st.find("60.000 +- –"), std::string::npos) << st;
  EXPECT_NE(st.find("1.000 +- –"), std::string::npos) << st;
  EXPECT_EQ(st.find("0.0 "), std::string::npos) << st;  // no CV of 0.0 %
}

TEST_F(RigRecordsTest, SpecimenEditInPlaceUntilATrialUsesItThenAsANewVersion) {
  Outcome r = rig("specimen add --from-reference 'sandy loam' --water 20");
  ASSERT_EQ(r.rc, 0) << r.err;
  r = rig("specimen edit 1 --height 40 --label B-7");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.rfind("specimen 1 edited in place (no trial uses it): label \"\" -> \"B-7\", height_mm 39.5 -> 40.0", 0),
            0u) << r.out;
  {
    auto s = db::Store::open(db());
    trial(s, 1, 2.0, 1.0, db::TrialStatus::completed);
  }
  r = rig("specimen edit 1 --water-mass 64.5");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.rfind("specimen 2 added, superseding specimen 1: water_mass_g 64.3 -> 64.5\n"
                        "  specimen 1 stays as trial(s) 1 used it; run the next trials on specimen 2\n", 0), 0u)
      << r.out;
  const json v1 = rig_json("specimen show 1 --json"), v2 = rig_json("specimen show 2 --json");
  EXPECT_DOUBLE_EQ(v1["water_mass_g"].get<double>(), 64.3);
  EXPECT_EQ(v1["superseded_by_id"], 2);
  EXPECT_EQ(v2["supersedes_id"], 1);
  EXPECT_EQ(v2["label"], "B-7");
  EXPECT_DOUBLE_EQ(v2["height_mm"].get<double>(), 40.0);
  EXPECT_EQ(rig_json("show 1 --json")["specimen_id"], 1);  // the trial keeps the values it used

  // Refused: the superseded version (exit 1), a value validate() refuses, nothing to change (exit 2).
  r = rig("specimen edit 1 --height 41");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("superseded by specimen 2: edit that one"), std::string::npos) << r.err;
  r = rig("specimen edit 2 --water 500");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("specimen edit: --water 500: must be 0-200 %"), std::string::npos) << r.err;
  EXPECT_EQ(rig("specimen edit 2").rc, 2);
  r = rig("specimen edit 2 --height 40");
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("unchanged"), std::string::npos) << r.out;

  // Audited with who asked and the values before and after.
  std::vector<json> edits;
  for (const auto& e : rig_json("audit --limit 0 --json"))
    if (e["action"] == "specimen.edited" || e["action"] == "specimen.superseded") edits.push_back(e);
  ASSERT_EQ(edits.size(), 2u);
  EXPECT_EQ(edits[0]["action"], "specimen.edited");
  EXPECT_EQ(edits[0]["caller_user"], db::this_process_caller().user);
  EXPECT_DOUBLE_EQ(edits[0]["details"]["before"]["height_mm"].get<double>(), 39.5);
  EXPECT_DOUBLE_EQ(edits[0]["details"]["after"]["height_mm"].get<double>(), 40.0);
  EXPECT_EQ(edits[1]["action"], "specimen.superseded");
  EXPECT_EQ(edits[1]["details"]["new_specimen_id"], 2);
  EXPECT_DOUBLE_EQ(edits[1]["details"]["before"]["water_mass_g"].get<double>(), 64.3);
}


// `rig export N --csv -`: the samples to stdout (it wrote files named "-" and "-.meta.csv"),
// the metadata only with --meta; a missing folder is refused and named (it was created).
TEST_F(RigRecordsTest, ExportDashIsStandardOutputAndAMissingFolderIsRefused) {
  Id t;
  {
    auto s = db::Store::open(db());
    t = trial(s, s.add_specimen(common::reference_specimen("sandy loam", 10)), 2.0, 1.0, db::TrialStatus::completed);
  }
  const std::string id = std::to_string(t);
  std::filesystem::create_directory(path("cwd"));
  Outcome r = rig_in(path("cwd"), "export " + id + " --csv -");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.rfind("t_s,displacement_mm,force_n,phase,", 0), 0u) << r.out.substr(0, 200);
  EXPECT_EQ(r.out.find("rows ->"), std::string::npos);  // the table alone on stdout
  EXPECT_NE(r.err.find("rows -> standard output"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("metadata not written (add --meta FILE to have it)"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::is_empty(path("cwd")));  // no "-", no "-.meta.csv"
  // Again: not refused as "exists".
  r = rig_in(path("cwd"), "export " + id + " --csv - --meta m.csv");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(test::read_file(path("cwd/m.csv")).find("trial_id," + id), std::string::npos);
  EXPECT_NE(r.err.find("metadata -> m.csv"), std::string::npos) << r.err;

  r = rig("export " + id + " --csv '" + path("nonexistent/dir/x.csv") + "'");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("folder " + path("nonexistent/dir") + " does not exist"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("nonexistent")));
}

// Records stored before input was checked: control characters are printed as visible
// escapes, so a stored operator cannot clear the screen or forge a line of `rig show`.
TEST_F(RigRecordsTest, ControlCharactersInStoredRecordsArePrintedEscaped) {
  const std::string forged = "kim\x1b[2J\r\nstatus:     completed";
  Id t;
  {
    auto s = db::Store::open(db());
    const Id sp = s.add_specimen(common::reference_specimen("sandy loam", 10));
    s.database().sql().exec("UPDATE specimens SET label = 'B-7' || char(27) || '[2J' || char(13) || char(10) || 'x'");
    const Id m = s.ensure_method(*common::find_builtin_method("paper-500"));
    auto start = test::start(sp, m);
    start.operator_name = forged;
    t = s.begin_trial(start);
    test::store_raw(s, t, test::synthetic_trial(2.0, 1.0).raw);
    s.complete_trial(t);
  }
  for (const std::string& cmd : std::vector<std::string>{"show " + std::to_string(t), "trials", "specimen list",
                                                         "specimen show 1", "audit --limit 0"}) {
    const Outcome r = rig(cmd);
    ASSERT_EQ(r.rc, 0) << cmd << ": " << r.err;
    EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << cmd << ": " << r.out;
    EXPECT_EQ(r.out.find('\r'), std::string::npos) << cmd << ": " << r.out;
  }
  const std::string show = rig("show " + std::to_string(t)).out;
  EXPECT_NE(show.find("kim\\e[2J\\r\\nstatus:     completed"), std::string::npos) << show;
  EXPECT_EQ(line_of(show, "status:"), "") << show;  // no forged line
  EXPECT_NE(rig("specimen list").out.find("B-7\\e[2J\\r\\nx"), std::string::npos);
  EXPECT_NE(rig("specimen show 1").out.find("B-7\\e[2J\\r\\nx"), std::string::npos);
  EXPECT_EQ(rig_json("show " + std::to_string(t) + " --json")["operator"], forged);  // JSON keeps the value
}

// Free text typed at the CLI is refused when it is not one line of printable text or too
// long, naming the flag (exit 2, nothing stored); numbers must be decimal.
TEST_F(RigRecordsTest, FreeTextAndNumbersAreCheckedAtInput) {
  const std::string ref = "specimen add --from-reference 'sandy loam' --water 10 ";
  struct Refused {
    std::string args, want;
  };
  const std::vector<Refused> refused = {
      {ref + "--label $'B-7\\e[2J'", "--label 'B-7\\e[2J': contains the control character ESC (0x1b) at character 4"},
      {ref + "--label " + std::string(101, 'x'), "--label '" + std::string(40, 'x') + "...': 101 characters: at most 100"},
      {ref + "--notes $'sieved\\nstatus: ok'", "--notes 'sieved\\nstatus: ok': contains the control character LF"},
      {ref + "--operator $'kim\\r'", "--operator: contains the control character CR (0x0d) at character 4"},
      {"specimen add --from-reference 'sandy loam' --water 0x14", "--water: '0x14' is not a decimal number"},
      {ref + "--height inf", "--height: 'inf' is not a decimal number"},
      {ref + "--dry-mass nan", "--dry-mass: 'nan' is not a decimal number"},
      {ref + "--water-mass ' 31.44'", "--water-mass: ' 31.44' is not a decimal number"},
      {"specimen add --texture loam --sand 70 --silt 20 --clay 10 --pl 20 --ll 30 --dry-mass 325.5 --height 40 "
       "--water 150 --water-mass 488.25",
       "--water (with --dry-mass, --water-mass and --height) 150: the water does not fit in the soil's pores"},
  };
  // Through bash for $'...': the control characters reach rig as bytes.
  for (const auto& x : refused) {
    std::string script = "'" + std::string(RIG_EXE) + "' --db '" + db() + "' " + x.args;
    test::write_file(path("cmd.sh"), script + "\n");
    const int st = std::system(("bash '" + path("cmd.sh") + "' >'" + path("out") + "' 2>'" + path("err") + "'").c_str());
    const std::string err = test::read_file(path("err"));
    EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 2) << x.args << ": " << err;
    EXPECT_NE(err.find(x.want), std::string::npos) << x.args << "\n want: " << x.want << "\n got: " << err;
  }
  EXPECT_FALSE(std::filesystem::exists(db()) && !rig_json("specimen list --json").empty());

  // The decimal forms still work.
  Outcome r = rig(ref + "--label B-7 --height 43.4 --water-mass 3.144e1");
  ASSERT_EQ(r.rc, 0) << r.err;
  {
    auto s = db::Store::open(db());
    trial(s, 1, 2.0, 1.0, db::TrialStatus::completed);
  }
  for (const std::string& args : {std::string("trial exclude 1 --reason $'slipped\\r\\nforged'"),
                                  std::string("trial exclude 1 --reason ") + std::string(201, 'r'),
                                  std::string("trial exclude 1 --reason slipped --operator $'\\e[2Jkim'")}) {
    test::write_file(path("cmd.sh"), "'" + std::string(RIG_EXE) + "' --db '" + db() + "' " + args + "\n");
    const int st = std::system(("bash '" + path("cmd.sh") + "' >'" + path("out") + "' 2>'" + path("err") + "'").c_str());
    EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 2) << args << ": " << test::read_file(path("err"));
  }
  EXPECT_NE(test::read_file(path("err")).find("--operator: contains the control character ESC"), std::string::npos);
  EXPECT_EQ(rig_json("show 1 --json")["excluded"], false);  // nothing stored
  EXPECT_TRUE(rig_json("show 1 --json")["exclusion"].is_null());
  test::write_file(path("cmd.sh"), "'" + std::string(RIG_EXE) + "' --db '" + db() +
                                       "' method copy paper-500 mine --set $'description=a\\nb'\n");
  const int st = std::system(("bash '" + path("cmd.sh") + "' >'" + path("out") + "' 2>'" + path("err") + "'").c_str());
  EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 2) << test::read_file(path("err"));
  EXPECT_NE(test::read_file(path("err")).find("method mine: description: contains the control character LF"),
            std::string::npos)
      << test::read_file(path("err"));
}

// `rig show` and `rig specimen show` print aligned "key: value" lines; --json the JSON.
TEST_F(RigRecordsTest, ShowAndSpecimenShowPrintReadableText) {
  ASSERT_EQ(rig("specimen add --from-reference 'sandy loam' --water 10 --label B-7").rc, 0);
  Outcome r = rig("specimen show 1");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.rfind("specimen 1\n", 0), 0u) << r.out;
  EXPECT_EQ(line_of(r.out, "  label:"), "  label:              B-7") << r.out;
  EXPECT_EQ(line_of(r.out, "  water content:"), "  water content:      10 % (dry basis)") << r.out;
  EXPECT_EQ(line_of(r.out, "  dry mass:"), "  dry mass:           314.37 g") << r.out;
  EXPECT_NE(line_of(r.out, "  dry bulk density:").find(" g/cm3"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('{'), std::string::npos) << r.out;
  EXPECT_EQ(rig_json("specimen show 1 --json")["label"], "B-7");

  {
    auto s = db::Store::open(db());
    trial(s, 1, 2.0, 1.0, db::TrialStatus::completed);
  }
  r = rig("show 1");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.rfind("trial 1: completed\n", 0), 0u) << r.out;
  EXPECT_EQ(line_of(r.out, "  method:"), "  method:     paper-500 v1") << r.out;
  EXPECT_EQ(line_of(r.out, "  specimen:").rfind("  specimen:   1 B-7 (sandy loam, 10 % water)", 0), 0u) << r.out;
  EXPECT_EQ(r.out.find('{'), std::string::npos) << r.out;  // the settings as text, not JSON
  EXPECT_EQ(rig_json("show 1 --json")["method"], "paper-500");
}

}  // namespace
}  // namespace rig
