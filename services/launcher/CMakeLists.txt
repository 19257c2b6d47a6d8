# services/launcher: what `actionpool up` is made of — the robot config's placeholder endpoints
# resolved into a run directory, the stack's state file, and the supervisor of the service
# processes. The `up` subcommand (services/cli/cmd_up.cpp) and the service tests use it.
file(GLOB _launcher_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(launcher
  SOURCES ${_launcher_src}
  PUBLIC_DEPS actionpool::proto actionpool::runtime nlohmann_json::nlohmann_json
  PRIVATE_DEPS pugixml::pugixml)
