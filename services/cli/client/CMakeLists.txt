# The command-line client's plumbing (actionpool::cli_client): finding the stack `actionpool up`
# started (its state file), --robot / --endpoint, one bounded request per call with the
# actionable "nothing answered" message, exit codes, tables and --json. The tasks, actions,
# pools, listeners, world and events subcommands (services/cli/cmd_*.cpp) are built on it.
file(GLOB _cli_client_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(cli_client
  SOURCES ${_cli_client_src}
  PUBLIC_DEPS actionpool::cli actionpool::launcher actionpool::runtime actionpool::proto)
