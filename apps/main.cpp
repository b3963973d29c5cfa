// hesa: one command, subcommands via CLI11. main() only wires parts together and is the one
// boundary where exceptions from start-up and tools are caught.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

#include "apps/command.hpp"
#include "apps/version.hpp"

namespace hesa::app {

std::vector<Registration>& registry() {
  static std::vector<Registration> r;
  return r;
}

}  // namespace hesa::app

int main(int argc, char** argv) {
  using namespace hesa::app;
  CLI::App root{"HESA hip exoskeleton controller: estimation, gait phase, assist, safety.", "hesa"};
  root.set_version_flag("--version", std::string("hesa ") + kVersion);
  root.require_subcommand(1);

  Commands commands;
  auto regs = registry();
  std::sort(regs.begin(), regs.end(), [](const Registration& a, const Registration& b) {
    return std::string(a.name) < std::string(b.name);
  });
  for (const auto& r : regs) r.fn(root, commands);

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
