# The uTask library (thesis §6.2.2, SPEC §6): atomic operations through the HAL that aPlans are
# built from. One file per uTask (or small family) in src/; each registers itself with a
# hal::UTaskRegistry. Add a file and it is built.
# OpenCV is private: the image-stitching uTask warps with it, no OpenCV type is in a public header.
find_package(OpenCV REQUIRED core imgproc)
file(GLOB _utasks_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(utasks
  SOURCES ${_utasks_src}
  PUBLIC_DEPS actionpool::hal_api
  PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(actionpool_utasks SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
