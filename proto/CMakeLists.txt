# proto/: the shared vocabulary — typed values, errors, the thesis' XML model and its
# loader/saver, and (later) the wire messages. Knows no service.
file(GLOB _proto_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(proto
  SOURCES ${_proto_src}
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS pugixml::pugixml)
