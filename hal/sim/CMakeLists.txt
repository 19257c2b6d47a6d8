# hal/sim: the simulator driver (world, robot platforms, sensors, camera renderer). A driver like
# any other: it implements the hal/api interfaces and is picked by name in the robot config.
find_package(OpenCV REQUIRED core imgproc imgcodecs features2d calib3d)
file(GLOB _sim_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(sim SOURCES ${_sim_src}
  PUBLIC_DEPS actionpool::hal_api actionpool::rtl actionpool::proto Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE_DEPS pugixml::pugixml)
target_include_directories(actionpool_sim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
