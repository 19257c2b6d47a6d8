# The pool service: the engine wired to the robot's durable state (and, in a later issue, to
# ZeroMQ). Only this layer knows both the engine and the world-model database.
file(GLOB _pool_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(pool
  SOURCES ${_pool_src}
  PUBLIC_DEPS actionpool::engine actionpool::worldmodel)
