// rig plot TRIAL | rig plot --series: one trial's force-depth curve (peaks marked, an
// extraction zoom for the adhesion) or the replicates of one condition with their mean ±
// SD, as SVG, or PNG through rsvg-convert (Debian package librsvg2-bin).
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "command_registry.hpp"
#include "rig/calibration/trial_figures.hpp"
#include "rig/common/csv.hpp"
#include "rig/common/reference.hpp"
#include "rig/db/store.hpp"
#include "rig/report/svg_plot.hpp"

namespace {

namespace fs = std::filesystem;
using rig::calibration::MeasuredCondition;

struct PlotArgs {
  std::optional<rig::db::Id> trial;
  bool series = false;
  std::string texture, method, out;
  std::optional<double> water, speed;
};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// An executable of that name on PATH, or "".
std::string on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ::access((fs::path(d) / name).c_str(), X_OK) == 0) return (fs::path(d) / name).string();
  return "";
}

// SVG text to a PNG file through rsvg-convert (no shell: the names are passed as they are).
void write_png(const std::string& svg, const std::string& png) {
  const std::string rsvg = on_path("rsvg-convert");
  if (rsvg.empty())
    throw CLI::ValidationError("--out", png + ": a PNG needs rsvg-convert (Debian package librsvg2-bin: "
                                        "apt-get install librsvg2-bin); --out FILE.svg works without it");
  const fs::path tmp = fs::path(png).string() + ".tmp.svg";
  std::ofstream(tmp, std::ios::binary) << svg;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl(rsvg.c_str(), "rsvg-convert", "-o", png.c_str(), tmp.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  if (pid > 0) ::waitpid(pid, &status, 0);
  fs::remove(tmp);
  if (pid < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("rsvg-convert failed writing '" + png + "' (exit status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
}

void write_figure(const rig::report::Figure& f, const std::string& out) {
  const std::string svg = rig::report::render_svg(f);
  if (ends_with(out, ".png")) {
    write_png(svg, out);
  } else {
    std::ofstream file(out, std::ios::binary);
    if (!(file << svg)) throw std::runtime_error("cannot write '" + out + "'");
  }
  std::cout << "plot: " << out << "\n";
}

// The one replicate series of the lab's trials the filters select (a series is one method
// at one condition); several: a usage error listing them.
MeasuredCondition one_series(rig::db::Store& store, const PlotArgs& a) {
  const std::string texture = a.texture.empty() ? "" : rig::common::normalize_texture(a.texture);
  std::vector<MeasuredCondition> hits;
  for (auto& m : rig::calibration::measured_series(store, a.speed))
    if ((texture.empty() || m.texture == texture) && (!a.water || std::abs(m.water_content_pct - *a.water) < 0.05) &&
        (a.method.empty() || m.method_name == a.method))
      hits.push_back(std::move(m));
  if (hits.size() == 1) return std::move(hits.front());
  std::string list;
  for (const auto& m : hits)
    list += "\n  --texture \"" + m.texture + "\" --water " + rig::common::csv_number(m.water_content_pct) +
            " --speed " + rig::common::csv_number(m.penetration_speed_mm_min) + " --method " + m.method_name + "  (v" +
            std::to_string(m.method_version) + ", " + rig::common::csv_number(m.penetration_depth_mm) + " mm deep, " +
            std::to_string(m.trial_ids.size()) + (m.trial_ids.size() == 1 ? " trial)" : " trials)");
  if (hits.empty()) throw CLI::ValidationError("--series", "no completed trials match (see `rig series`)");
  throw CLI::ValidationError("--series", std::to_string(hits.size()) + " series match; choose one:" + list);
}

void add_plot_commands(CLI::App& app, rig::cli::GlobalOptions& global) {
  auto a = std::make_shared<PlotArgs>();
  auto* cmd = app.add_subcommand("plot", "Plot a trial (force against depth, peaks, extraction zoom) or, with "
                                         "--series, the replicates of one series (a method at a condition) with their mean ± SD");
  auto* trial = cmd->add_option("trial", a->trial, "trial id");
  auto* series = cmd->add_flag("--series", a->series, "the replicates of one series (see --texture, --water, --speed, --method)");
  cmd->add_option("--texture", a->texture, "with --series: texture, e.g. \"sandy loam\"")->needs(series);
  cmd->add_option("--water", a->water, "with --series: water content, % dry basis")->needs(series);
  cmd->add_option("--speed", a->speed, "with --series: penetration speed, mm/min")->needs(series);
  cmd->add_option("--method", a->method, "with --series: the method's name (two methods at one condition are two series)")
      ->needs(series);
  cmd->add_option("--out", a->out, "output file, .svg or .png (default trial-N.svg or series-CONDITION.svg)");
  trial->excludes(series);
  cmd->callback([a, &global] {
    if (!a->trial && !a->series) throw CLI::ValidationError("plot", "give a trial id or --series");
    if (!a->out.empty() && !ends_with(a->out, ".svg") && !ends_with(a->out, ".png"))
      throw CLI::ValidationError("--out", a->out + ": must end in .svg or .png");
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global), rig::db::OpenMode::read_only);
    if (a->trial) {
      const auto f = rig::calibration::stored_trial_figure(store, *a->trial);
      write_figure(f, a->out.empty() ? "trial-" + std::to_string(*a->trial) + ".svg" : a->out);
      return;
    }
    const auto m = one_series(store, *a);
    write_figure(rig::calibration::stored_series_figure(store, m),
                 a->out.empty() ? "series-" + rig::calibration::condition_stem(m) + ".svg" : a->out);
  });
}

const bool registered = rig::cli::register_group("plot", &add_plot_commands);

}  // namespace
