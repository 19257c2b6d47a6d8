file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
actionpool_test(test_hal_api SOURCES ${_src} LIBS actionpool::hal_api)
