// rig method list|show: the built-in protocols (and, with a database, stored ones).
#include <iostream>

#include "command_registry.hpp"
#include "rig/common/method.hpp"

namespace {

void add_method_commands(CLI::App& app, rig::cli::GlobalOptions&) {
  auto* method = app.add_subcommand("method", "Test methods (protocols)");
  method->require_subcommand(1);
  auto* list = method->add_subcommand("list", "List the test methods");
  list->callback([] {
    for (const auto& m : rig::common::builtin_methods())
      std::cout << m.name << "  v" << m.version << "  " << m.description << "\n";
  });
  auto* show = method->add_subcommand("show", "Show one method as JSON");
  static std::string name;
  show->add_option("name", name, "method name")->required();
  show->callback([] {
    auto m = rig::common::find_builtin_method(name);
    if (!m) throw std::runtime_error("no method named '" + name + "' (see `rig method list`)");
    std::cout << rig::common::to_json(*m) << "\n";
  });
}

const bool registered = rig::cli::register_group("method", &add_method_commands);

}  // namespace
