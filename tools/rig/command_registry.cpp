#include "command_registry.hpp"

#include <cstdlib>
#include <map>

#include "rig/common/paths.hpp"

namespace rig::cli {
namespace {
std::map<std::string, AddCommands>& groups() {
  static std::map<std::string, AddCommands> g;  // ordered: stable --help
  return g;
}
}  // namespace

bool register_group(const std::string& name, AddCommands add) {
  groups()[name] = std::move(add);
  return true;
}

void add_all_groups(CLI::App& app, GlobalOptions& global) {
  for (auto& [name, add] : groups()) add(app, global);
}

std::string resolve_db_path(const GlobalOptions& g) {
  if (!g.db_path.empty()) return g.db_path;
  if (const char* e = std::getenv("RIG_DB")) return e;
  return common::default_db_path();
}

std::string resolve_socket_path(const GlobalOptions& g) {
  if (!g.socket_path.empty()) return g.socket_path;
  if (const char* e = std::getenv("RIG_SOCKET")) return e;
  return common::default_socket_path();
}

}  // namespace rig::cli
