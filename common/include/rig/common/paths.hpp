#pragma once
#include <string>

namespace rig::common {

// Where the data lives when nothing is configured (README "Where the data lives"):
// $RIG_HOME (default ./var, relative to the working directory) holds soilrig.db,
// rigd.sock and exports/. Under systemd the unit sets RIG_HOME=/var/lib/soilrig and the
// socket to /run/soilrig/rigd.sock through its config file.
std::string default_home();
std::string default_db_path();
std::string default_socket_path();

}  // namespace rig::common
