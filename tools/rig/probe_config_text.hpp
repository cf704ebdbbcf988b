#pragma once
// The [indicator] and [stand] sections `rig probe` found, as rigd's TOML (the keys of
// rig/control/config.hpp: port baud framing format mode device_id / port baud framing
// protocol), and their splicing into an existing configuration file's text: only the
// lines of those keys in those two sections change, so every other section, key and
// comment of the file stays as it was.
#include <string>
#include <utility>
#include <vector>

namespace rig::cli {

// One key and its value already written as TOML ("\"/dev/ttyUSB0\"", "9600").
using TomlKeys = std::vector<std::pair<std::string, std::string>>;

// A basic TOML string: quotes, backslashes and control characters escaped.
std::string toml_string(const std::string& s);

// "[name]\nkey = value\n..." (a blank line is not included).
std::string render_section(const std::string& name, const TomlKeys& keys);

// `text` with section `name`'s keys set to `keys`: an existing "key = ..." line of that
// section is replaced (a comment after its value kept), a missing key is added after the
// section's last key line, a missing section is appended at the end. Keys of the section
// not in `keys` stay. The section header must be a plain "[name]" line (dotted or inline
// forms of the same table are not recognised: rigd's reference file uses none).
std::string splice_section(const std::string& text, const std::string& name, const TomlKeys& keys);

}  // namespace rig::cli
