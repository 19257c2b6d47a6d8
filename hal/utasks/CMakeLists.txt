# The uTask library (thesis §6.2.2, SPEC §6): atomic operations through the HAL that aPlans are
# built from. One file per uTask (or small family) in src/; each registers itself with a
# hal::UTaskRegistry. Add a file and it is built.
file(GLOB _utasks_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(utasks
  SOURCES ${_utasks_src}
  PUBLIC_DEPS actionpool::hal_api)
