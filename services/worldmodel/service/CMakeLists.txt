# The world-model service (node "worldmodel"): wm.* requests and the wm.object change stream over
# the world-model library. The observation fusion front (track keys, filtered estimates, batches)
# is the perception library's WorldModelSink, shared rather than written twice.
actionpool_library(worldmodel_service
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/worldmodel_service.cpp
  PUBLIC_DEPS actionpool::runtime
  PRIVATE_DEPS actionpool::worldmodel actionpool::perception_worldmodel)
target_include_directories(actionpool_worldmodel_service PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

add_executable(actionpool-worldmodel main.cpp)
target_link_libraries(actionpool-worldmodel PRIVATE actionpool::worldmodel_service actionpool::warnings)
set_target_properties(actionpool-worldmodel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
