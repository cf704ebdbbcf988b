#include "rig/campaign/manifest.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>

#include "rig/campaign/atomic_file.hpp"
#include "rig/campaign/process.hpp"
#include "rig/campaign/task.hpp"

namespace rig::campaign {
namespace fs = std::filesystem;
using nlohmann::json;

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string manifest_path(const std::string& folder) { return (fs::path(folder) / "manifest.json").string(); }

Manifest read_manifest(const std::string& folder) {
  const std::string path = manifest_path(folder);
  try {
    const json j = json::parse(read_file(path));
    Manifest m;
    m.id = j.at("id").get<std::string>();
    m.state = j.at("state").get<std::string>();
    m.command = j.at("command").get<std::vector<std::string>>();
    m.cwd = j.at("cwd").get<std::string>();
    m.created_unix_s = j.at("created_unix_s").get<double>();
    m.updated_unix_s = j.at("updated_unix_s").get<double>();
    for (const auto& r : j.at("jobs"))
      m.jobs.push_back({r.at("id").get<std::string>(), r.at("list_file").get<std::string>(),
                        r.at("tasks").get<std::size_t>(), r.at("submitted_unix_s").get<double>()});
    return m;
  } catch (const std::exception& e) {
    throw std::runtime_error("campaign manifest '" + path + "' refused: " + e.what());
  }
}

void write_manifest(const std::string& folder, Manifest m) {
  m.updated_unix_s = unix_now_s();
  json jobs = json::array();
  for (const auto& r : m.jobs)
    jobs.push_back({{"id", r.id}, {"list_file", r.list_file}, {"tasks", r.tasks}, {"submitted_unix_s", r.submitted_unix_s}});
  const json j = {{"id", m.id},
                  {"state", m.state},
                  {"command", m.command},
                  {"cwd", m.cwd},
                  {"created_unix_s", m.created_unix_s},
                  {"updated_unix_s", m.updated_unix_s},
                  {"jobs", jobs}};
  write_file_atomic(manifest_path(folder), j.dump(2) + "\n");
}

std::vector<std::string> campaign_ids(const std::string& root) {
  std::vector<std::pair<double, std::string>> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    if (!e.is_directory() || !fs::exists(e.path() / "manifest.json")) continue;
    found.emplace_back(read_manifest(e.path().string()).created_unix_s, e.path().filename().string());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> ids;
  for (auto& [t, id] : found) ids.push_back(id);
  return ids;
}

CampaignStatus campaign_status(const std::string& folder) {
  const Manifest m = read_manifest(folder);
  CampaignStatus s;
  std::set<std::string> finished;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(folder) / "tasks", ec))
    if (e.path().extension() == ".json") ++s.tasks;
  for (const auto& e : fs::directory_iterator(fs::path(folder) / "results", ec)) {
    if (e.path().extension() != ".json") continue;
    std::optional<TaskResult> r;
    try {
      r = result_from_json(read_file(e.path().string()), e.path().string());
    } catch (const std::runtime_error&) {
      ++s.bad_results;  // the run that reads it names the file; a listing goes on
      continue;
    }
    ++s.done;
    if (!r->ok) ++s.failed_runs;
    s.cpu_hours += std::max(0.0, r->finished_unix_s - r->started_unix_s) / 3600.0;
  }
  if (!m.jobs.empty()) {
    std::string ids;
    for (const auto& j : m.jobs) ids += (ids.empty() ? "" : ",") + j.id;
    const auto q = run_command({"squeue", "-h", "-r", "-j", ids, "-o", "%T"});
    if (q.exit_code == 0) {
      std::size_t pos = 0;
      while (pos < q.out.size()) {
        const auto end = q.out.find('\n', pos);
        const std::string state = q.out.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        if (state == "RUNNING" || state == "COMPLETING") ++s.running;
        else if (state == "PENDING") ++s.pending;
        if (end == std::string::npos) break;
        pos = end + 1;
      }
    }
  }
  s.wall_s = (m.state == "running" ? unix_now_s() : m.updated_unix_s) - m.created_unix_s;
  return s;
}

void cancel_campaign(const std::string& folder) {
  Manifest m = read_manifest(folder);
  if (!m.jobs.empty()) {
    std::vector<std::string> argv = {"scancel"};
    for (const auto& j : m.jobs) argv.push_back(j.id);
    const auto r = run_command(argv);
    if (r.exit_code != 0) throw std::runtime_error("scancel failed (" + std::to_string(r.exit_code) + "): " + r.err);
  }
  m.state = "cancelled";
  write_manifest(folder, m);
}

}  // namespace rig::campaign
