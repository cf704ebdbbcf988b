#pragma once
// Man pages and bash completion written from a CLI11 app itself (its commands, options,
// descriptions and footers), so they cannot drift from the parser. Each executable adds
// the hidden options with add_doc_options(); the build runs them (tools/cli_docs).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace rig::cli_docs {

struct ManInfo {
  std::string program;               // "rig"
  std::string version;               // "0.9.0"
  std::vector<std::string> see_also;  // other pages of the product, section 1
};

// The app as a man(7) page of section 1: NAME, SYNOPSIS, DESCRIPTION, OPTIONS, COMMANDS
// (every subcommand, nested ones too, with its options and footer), the app's footer
// (exit status, environment) and SEE ALSO. Hidden options and commands are left out.
std::string man_page(const CLI::App& app, const ManInfo& info);

// A bash script defining _<program>() and `complete -F` for it: commands by position,
// each command's options after "-", files after an option that takes a value. Needs no
// bash-completion helpers.
std::string bash_completion(const CLI::App& app, const std::string& program);

// Hidden --generate-man FILE and --generate-completion FILE: write the page or the script
// and end the parse with CLI::Success (exit 0, nothing else done).
void add_doc_options(CLI::App& app, ManInfo info);

}  // namespace rig::cli_docs
