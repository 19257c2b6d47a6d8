# The Action pool engine: pools, Tasks, control, learned statistics and the aPlan interpreter.
# A library with no network; the pool service wires it to ZeroMQ.
file(GLOB _engine_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(engine
  SOURCES ${_engine_src}
  PUBLIC_DEPS actionpool::proto actionpool::hal_api)
