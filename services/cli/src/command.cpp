#include "actionpool/cli/command.hpp"

#include <algorithm>
#include <exception>

namespace actionpool::cli {

namespace {

struct State {
  std::vector<Command> commands;
  std::vector<std::string> conflicts;
};

// Function-local: registrars in other translation units may run before any global here exists.
State& state() {
  static State s;
  return s;
}

void print_help(std::ostream& out) {
  out << "usage: actionpool <subcommand> [arguments]\n\nsubcommands:\n";
  const auto commands = Registry::all();
  std::size_t width = 4;  // "help"
  for (const Command& c : commands) width = std::max(width, c.name.size());
  for (const Command& c : commands) {
    out << "  " << c.name << std::string(width - c.name.size() + 3, ' ') << c.summary << '\n';
  }
  out << "  help" << std::string(width - 4 + 3, ' ') << "show this list, or a subcommand's usage\n";
  out << "\nRun 'actionpool help <subcommand>' for its usage.\n";
}

void print_usage(const Command& c, std::ostream& out) {
  out << c.usage;
  if (!c.usage.empty() && c.usage.back() != '\n') out << '\n';
}

}  // namespace

void Registry::add(const Command& command) {
  State& s = state();
  const bool taken = std::any_of(s.commands.begin(), s.commands.end(),
                                 [&](const Command& c) { return c.name == command.name; });
  if (taken || command.name == "help") {
    s.conflicts.emplace_back(command.name);
    return;
  }
  s.commands.push_back(command);
}

std::vector<Command> Registry::all() {
  std::vector<Command> out = state().commands;
  std::sort(out.begin(), out.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
  return out;
}

const Command* Registry::find(std::string_view name) {
  const auto& commands = state().commands;
  const auto it = std::find_if(commands.begin(), commands.end(),
                               [&](const Command& c) { return c.name == name; });
  return it == commands.end() ? nullptr : &*it;
}

std::vector<std::string> Registry::conflicts() { return state().conflicts; }

int dispatch(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  for (const std::string& name : Registry::conflicts()) {
    err << "actionpool: subcommand '" << name << "' is registered twice (or shadows 'help'); "
        << "rename one of its cmd_*.cpp files\n";
  }
  if (!Registry::conflicts().empty()) return kExitFailure;

  if (args.empty()) {
    print_help(err);
    return kExitUsage;
  }
  const std::string& name = args[0];
  if (name == "help" || name == "--help" || name == "-h") {
    if (args.size() == 1) {
      print_help(out);
      return kExitOk;
    }
    if (const Command* c = Registry::find(args[1])) {
      print_usage(*c, out);
      return kExitOk;
    }
    err << "actionpool: unknown subcommand '" << args[1] << "'\n\n";
    print_help(err);
    return kExitUsage;
  }
  const Command* command = Registry::find(name);
  if (!command) {
    err << "actionpool: unknown subcommand '" << name << "'\n\n";
    print_help(err);
    return kExitUsage;
  }
  const auto rest = args.subspan(1);
  if (rest.size() == 1 && (rest[0] == "--help" || rest[0] == "-h")) {
    print_usage(*command, out);
    return kExitOk;
  }
  try {
    return command->run(rest, out, err);
  } catch (const std::exception& e) {
    err << "actionpool " << name << ": internal error: " << e.what() << '\n';
  } catch (...) {
    err << "actionpool " << name << ": internal error (unknown exception)\n";
  }
  return kExitFailure;
}

}  // namespace actionpool::cli
