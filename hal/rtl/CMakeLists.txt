# hal/rtl: the real-time layer (thesis §6.2.3-6.2.4): line map, roadmap planner (Algorithm 2),
# reactive obstacle avoidance with panic (Algorithm 1), and the base and PTU Resources. Knows the
# hal interfaces only; the simulator and hardware drivers implement MotionDriver / PtuDriver.
file(GLOB _rtl_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(rtl SOURCES ${_rtl_src} PUBLIC_DEPS actionpool::hal_api)
