# The embedded demo (`actionpool demo`) and its straight-line KinematicResource. Kept out of the
# product libraries: only the demo subcommand, tests and benchmarks link it.
file(GLOB _demo_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(demo
  SOURCES ${_demo_src}
  PUBLIC_DEPS actionpool::engine actionpool::hal_api)
