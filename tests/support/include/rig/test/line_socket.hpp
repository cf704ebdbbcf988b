#pragma once
// One request line to a line-protocol Unix socket (rig-emulate's control socket) and the
// one reply line back (3 s at most).
#include <string>

namespace rig::test {

// Throws std::runtime_error if nothing listens on socket_path.
std::string unix_request(const std::string& socket_path, const std::string& line);

}  // namespace rig::test
