// How `hesa` subcommands are wired: each apps/cmd_*.cpp registers its subcommand(s) and the
// function that runs it. Exceptions from parts are caught once, in main.cpp.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace hesa::app {

/// Exit codes of every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  ///< bad input, a fault, a failed check
inline constexpr int kExitUsage = 2;    ///< wrong arguments, or a subcommand not built yet

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};
using Commands = std::vector<Command>;

/// Registers a subcommand that is part of the command contract but not built yet: it says so
/// plainly and exits 2 (it never pretends to work).
void add_pending(CLI::App& parent, Commands& commands, const std::string& name,
                 const std::string& description, const std::string& issue);

// One per apps/cmd_*.cpp.
void register_config_commands(CLI::App& root, Commands& commands);
void register_pending_commands(CLI::App& root, Commands& commands);

}  // namespace hesa::app
