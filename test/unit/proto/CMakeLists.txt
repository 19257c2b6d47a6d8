file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
actionpool_test(test_proto SOURCES ${_src} LIBS actionpool::proto)
