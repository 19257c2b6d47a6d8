#pragma once
// Subcommands of the `actionpool` command. Each lives in services/cli/cmd_<name>.cpp and registers
// itself with a static Registrar; main.cpp only calls dispatch(). Keep the logic in a library and
// let the cmd file parse arguments and call it:
//
//   namespace {
//   int run(std::span<const std::string> args, std::ostream& out, std::ostream& err) { ... }
//   const actionpool::cli::Registrar registrar{{"name", "one-line summary", "usage: ...", &run}};
//   }
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace actionpool::cli {

// Exit codes shared by every subcommand.
inline constexpr int kExitOk = 0;       // done / everything valid
inline constexpr int kExitFailure = 1;  // the subcommand ran and found a problem
inline constexpr int kExitUsage = 2;    // bad command line (unknown subcommand or option)

struct Command {
  std::string_view name;
  std::string_view summary;  // one line, shown by `actionpool help`
  std::string_view usage;    // shown by `actionpool help <name>` and `actionpool <name> --help`
  // args: what follows the subcommand name. Returns an exit code.
  int (*run)(std::span<const std::string> args, std::ostream& out, std::ostream& err) = nullptr;
};

class Registry {
 public:
  static void add(const Command& command);       // called by Registrar during static initialisation
  static std::vector<Command> all();             // sorted by name
  static const Command* find(std::string_view name);
  static std::vector<std::string> conflicts();   // names registered more than once
};

struct Registrar {
  explicit Registrar(const Command& command) { Registry::add(command); }
};

// `actionpool <args...>` (args without the program name): help, usage errors, or the subcommand.
// Exceptions escaping a subcommand are reported on err and give kExitFailure.
int dispatch(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace actionpool::cli
