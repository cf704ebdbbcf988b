#include "rig/common/paths.hpp"

#include <cstdlib>

namespace rig::common {

std::string default_home() {
  if (const char* h = std::getenv("RIG_HOME"); h && *h) return h;
  return "var";
}
std::string default_db_path() { return default_home() + "/soilrig.db"; }
std::string default_socket_path() { return default_home() + "/rigd.sock"; }

}  // namespace rig::common
