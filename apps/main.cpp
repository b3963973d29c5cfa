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

namespace {

/// The subcommand contract (task issues, formats.md). What no cmd_*.cpp registers yet is added
/// as "not implemented yet", so `--help` is true about what exists.
struct Planned {
  const char* group;  ///< "" for top level
  const char* name;
  const char* description;
  const char* issue;
};
constexpr Planned kPlanned[] = {
    {"", "run", "run the controller in real time", "issue 8"},
    {"", "replay", "run the controller over a raw yIMU log", "issue 3"},
    {"", "sim", "closed-loop simulated HESA and fault campaign", "issue 5"},
    {"", "monitor", "live view of DDS telemetry", "issue 8"},
    {"", "calibrate", "fit temperature compensation from a thermal log", "issue 3"},
    {"", "orientation", "orientation filter over an imu-csv file", "issue 3"},
    {"", "analyze", "IMU characterisation report", "issue 9"},
    {"", "phase", "gait phase estimator over an angle file", "issue 4"},
    {"", "record", "record raw-log v1 from the configured devices", "issue 7"},
    {"config", "check", "validate a device file", "issue 2"},
    {"imu", "status", "live rates and health per device", "issue 7"},
    {"actuators", "check", "bring each drive up at zero torque and report", "issue 6"},
};

bool registered(const char* name) {
  return std::any_of(registry().begin(), registry().end(),
                     [&](const Registration& r) { return std::string(r.name) == name; });
}

void add_pending(CLI::App& parent, Commands& commands, const Planned& p) {
  CLI::App* sub = parent.add_subcommand(
      p.name, std::string(p.description) + " [not built yet: " + p.issue + "]");
  sub->allow_extras();
  const std::string full = std::string(p.group).empty()
                               ? std::string(p.name)
                               : std::string(p.group) + " " + p.name;
  const std::string issue = p.issue;
  commands.push_back({sub, [full, issue]() {
                        std::fprintf(stderr,
                                     "hesa %s: not implemented yet (tracked in %s); nothing "
                                     "was done.\n",
                                     full.c_str(), issue.c_str());
                        return kExitUsage;
                      }});
}

void add_planned(CLI::App& root, Commands& commands) {
  for (const auto& p : kPlanned) {
    const std::string group = p.group;
    if (group.empty()) {
      if (!registered(p.name)) add_pending(root, commands, p);
      continue;
    }
    if (registered(p.group)) continue;  // the real group owns all its subcommands
    CLI::App* parent = nullptr;
    try {
      parent = root.get_subcommand(group);
    } catch (const CLI::OptionNotFound&) {
      parent = root.add_subcommand(group, group + " tools");
      parent->require_subcommand(1);
    }
    add_pending(*parent, commands, p);
  }
}

}  // namespace
}  // namespace hesa::app

int main(int argc, char** argv) {
  using namespace hesa::app;
  CLI::App root{"HESA hip exoskeleton controller: estimation, gait phase, assist, safety.",
                "hesa"};
  root.set_version_flag("--version", std::string("hesa ") + kVersion);
  root.require_subcommand(1);

  Commands commands;
  auto regs = registry();
  std::sort(regs.begin(), regs.end(), [](const Registration& a, const Registration& b) {
    return std::string(a.name) < std::string(b.name);
  });
  for (const auto& r : regs) r.fn(root, commands);
  add_planned(root, commands);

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
