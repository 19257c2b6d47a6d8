# hal/: Resource and sensor interfaces (api), the simulator driver (sim), the real-time layer
# (rtl) and the uTask library (utasks). hal knows no pool.
file(GLOB _hal_api_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api/src/*.cpp)
add_library(actionpool_hal_api STATIC ${_hal_api_src})
add_library(actionpool::hal_api ALIAS actionpool_hal_api)
target_include_directories(actionpool_hal_api PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/api/include>)
target_link_libraries(actionpool_hal_api PUBLIC actionpool::proto Threads::Threads PRIVATE actionpool::warnings)

foreach(part sim rtl utasks)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
