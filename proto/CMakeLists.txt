# proto/: the shared vocabulary — typed values, errors, the thesis' XML model and its
# loader/saver, and (later) the wire messages. Knows no service.
file(GLOB _proto_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(proto
  SOURCES ${_proto_src}
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS pugixml::pugixml)

# The wire schemas in proto/schema/ are generated from the message types:
#   cmake --build build --target wire_schemas
add_executable(actionpool_wire_schemas tools/wire_schemas.cpp)
target_link_libraries(actionpool_wire_schemas PRIVATE actionpool::proto actionpool::warnings)
add_custom_target(wire_schemas
  COMMAND actionpool_wire_schemas ${CMAKE_CURRENT_SOURCE_DIR}/schema
  DEPENDS actionpool_wire_schemas
  COMMENT "Regenerating proto/schema/*.json from the wire message types")
