# The perception service (node "perception"): the agents on hal's sensor streams, writing to the
# worldmodel service over the wire; the attention controller decides which run.
actionpool_library(perception_service
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/perception_service.cpp
  PUBLIC_DEPS actionpool::runtime actionpool::proto
  PRIVATE_DEPS actionpool::perception)

add_executable(actionpool-perception main.cpp)
target_link_libraries(actionpool-perception PRIVATE actionpool::perception_service actionpool::warnings)
set_target_properties(actionpool-perception PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
