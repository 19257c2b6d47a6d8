# The hal service (SPEC §3, §6): the robot of the config's driver and its real-time layer behind
# the node "hal". Library actionpool::hal_service (tested directly and over sockets) + actionpool-hal.
file(GLOB _hal_service_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(hal_service
  SOURCES ${_hal_service_src}
  PUBLIC_DEPS actionpool::runtime actionpool::hal_api
  PRIVATE_DEPS actionpool::sim actionpool::utasks)

add_executable(actionpool-hal main.cpp)
target_link_libraries(actionpool-hal PRIVATE actionpool::hal_service actionpool::warnings)
set_target_properties(actionpool-hal PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
