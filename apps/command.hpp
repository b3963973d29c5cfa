// How `hesa` subcommands are wired. Each apps/cmd_*.cpp registers itself with
// HESA_REGISTER_COMMAND, so `hesa --help` lists exactly the subcommands this build has.
// Exceptions from parts are caught once, in main.cpp.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace hesa::app {

/// Exit codes of every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  ///< bad input, a fault, a failed check
inline constexpr int kExitUsage = 2;    ///< wrong arguments

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};
using Commands = std::vector<Command>;

using RegisterFn = void (*)(CLI::App& root, Commands& commands);

struct Registration {
  const char* name;  ///< the top-level subcommand (or group) it adds
  RegisterFn fn;
};
std::vector<Registration>& registry();

struct Registrar {
  Registrar(const char* name, RegisterFn fn) { registry().push_back({name, fn}); }
};

/// Registers `fn`, which adds the top-level subcommand or group `name`.
#define HESA_REGISTER_COMMAND(name, fn) \
  static const ::hesa::app::Registrar hesa_registrar_##fn { name, &fn }

}  // namespace hesa::app
