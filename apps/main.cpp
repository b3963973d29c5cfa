// hesa: one command, subcommands via CLI11. main() only wires parts together and is the one
// boundary where exceptions from start-up and tools are caught.
#include <cstdio>
#include <exception>
#include <string>

#include "apps/command.hpp"
#include "apps/version.hpp"

namespace hesa::app {

void add_pending(CLI::App& parent, Commands& commands, const std::string& name,
                 const std::string& description, const std::string& issue) {
  CLI::App* sub = parent.add_subcommand(name, description + " [not built yet: " + issue + "]");
  sub->allow_extras();
  const std::string full = parent.get_name() == "hesa" ? name : parent.get_name() + " " + name;
  commands.push_back({sub, [full, issue]() {
                        std::fprintf(stderr,
                                     "hesa %s: not implemented yet (tracked in %s); nothing was "
                                     "done.\n",
                                     full.c_str(), issue.c_str());
                        return kExitUsage;
                      }});
}

}  // namespace hesa::app

int main(int argc, char** argv) {
  using namespace hesa::app;
  CLI::App root{"HESA hip exoskeleton controller: estimation, gait phase, assist, safety.",
                "hesa"};
  root.set_version_flag("--version", std::string("hesa ") + kVersion);
  root.require_subcommand(1);
  root.fallthrough(false);

  Commands commands;
  register_config_commands(root, commands);
  register_pending_commands(root, commands);

  try {
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    root.exit(e);
    return kExitUsage;
  }

  for (const auto& command : commands) {
    if (command.app->parsed()) {
      try {
        return command.run();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "hesa %s: error: %s\n", command.app->get_name().c_str(), e.what());
        return kExitFailure;
      }
    }
  }
  std::fprintf(stderr, "hesa: no subcommand given; see hesa --help\n");
  return kExitUsage;
}
