// hesa config check FILE
#include <cstdio>
#include <string>

#include "apps/command.hpp"

namespace hesa::app {

void register_config_commands(CLI::App& root, Commands& commands) {
  CLI::App* config = root.add_subcommand("config", "device file tools");
  config->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  CLI::App* check = config->add_subcommand("check", "validate a device file and report");
  check->add_option("file", *file, "device file (YAML)")->required();
  add_pending(*config, commands, "schema", "print every key with type, unit, range", "issue 2");
  commands.push_back({check, [file]() {
                        std::fprintf(stderr, "hesa config check: not implemented yet (issue 2)\n");
                        return kExitUsage;
                      }});
}

}  // namespace hesa::app
