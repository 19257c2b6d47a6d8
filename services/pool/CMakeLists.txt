# The pool service: the engine wired to the robot's durable state (and, in a later issue, to
# ZeroMQ). Only this layer knows both the engine and the world-model database.
file(GLOB _pool_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(pool
  SOURCES ${_pool_src}
  PUBLIC_DEPS actionpool::engine actionpool::worldmodel)

# The pool service itself: the engine on a runtime::Loop behind the node "pool.<resource>", its
# Resource and hardware uTasks in hal over the wire. Library actionpool::pool_service + actionpool-pool.
file(GLOB _pool_service_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/service/*.cpp)
actionpool_library(pool_service
  SOURCES ${_pool_service_src}
  PUBLIC_DEPS actionpool::pool actionpool::engine actionpool::runtime
  PRIVATE_DEPS actionpool::sim actionpool::utasks)

add_executable(actionpool-pool main.cpp)
target_link_libraries(actionpool-pool PRIVATE actionpool::pool_service actionpool::warnings)
set_target_properties(actionpool-pool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
