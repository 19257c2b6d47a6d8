// The `actionpool` command: dispatches to the subcommands registered by the cmd_*.cpp files.
#include <iostream>
#include <string>
#include <vector>

#include "actionpool/cli/command.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return actionpool::cli::dispatch(args, std::cout, std::cerr);
}
