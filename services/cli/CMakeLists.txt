# services/cli: the `actionpool` command. The library actionpool::cli holds everything worth
# testing (the subcommand registry and dispatcher, the validator, ...); the executable is main.cpp
# plus one cmd_<name>.cpp per subcommand, compiled directly into it so that each file's static
# Registrar is never dropped by the linker.
#
# Adding a subcommand needs no edit here: create cmd_<name>.cpp (see command.hpp). If it needs a
# library beyond actionpool::cli, add cmd_<name>.cmake beside it, e.g.
#   target_link_libraries(actionpool PRIVATE actionpool::engine)
# Every cmd_*.cmake is included after the targets below exist.
file(GLOB _cli_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(cli
  SOURCES ${_cli_src}
  PUBLIC_DEPS actionpool::proto
  PRIVATE_DEPS actionpool::engine actionpool::utasks)

file(GLOB _cli_cmds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(actionpool main.cpp ${_cli_cmds})
target_link_libraries(actionpool PRIVATE actionpool::cli actionpool::warnings)
set_target_properties(actionpool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_subdirectory(demo)
add_subdirectory(client)

file(GLOB _cli_hooks CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cmake)
foreach(_hook ${_cli_hooks})
  include(${_hook})
endforeach()
