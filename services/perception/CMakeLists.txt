# Perception agents (SPEC §1.10, thesis §5.5): sensor data -> world-model observations, written
# through an ObservationSink so agents do not depend on the database. OpenCV stays private: public
# headers use the HAL's plain sensor structs (Eigen only where a filter's state is the contract).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d calib3d)
file(GLOB _perception_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER _perception_src EXCLUDE REGEX "worldmodel_sink\\.cpp$")
actionpool_library(perception
  SOURCES ${_perception_src}
  PUBLIC_DEPS actionpool::proto actionpool::hal_api Eigen3::Eigen
  PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(actionpool_perception SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# The adapter onto the world-model library, only where that library is built.
if(TARGET actionpool::worldmodel AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/worldmodel_sink.cpp)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
  actionpool_library(perception_worldmodel
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/worldmodel_sink.cpp
    PUBLIC_DEPS actionpool::perception actionpool::worldmodel
    PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs)
  target_include_directories(actionpool_perception_worldmodel SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
add_subdirectory(service)
