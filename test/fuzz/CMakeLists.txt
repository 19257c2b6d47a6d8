# libFuzzer targets (SPEC §9 "the parsers are fuzzed"). Wired from test/CMakeLists.txt with
#   if(ACTIONPOOL_BUILD_FUZZ) add_subdirectory(fuzz) endif()
# and needs clang:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DACTIONPOOL_BUILD_FUZZ=ON
#   cmake --build build-fuzz --target fuzz_xml
#   build-fuzz/fuzz/fuzz_xml -max_total_time=60 -max_len=4096 <scratch dir> test/fuzz/proto/corpus
# (the scratch dir first: libFuzzer writes new inputs into the first corpus folder).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(STATUS "fuzz targets need clang (-fsanitize=fuzzer); skipped")
  return()
endif()

function(actionpool_fuzz name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE actionpool::warnings ${ARG_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

# The loader itself must be instrumented too, so fuzz_xml compiles proto's XML sources directly.
file(GLOB _proto_xml_src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/proto/src/*.cpp)
actionpool_fuzz(fuzz_xml SOURCES proto/fuzz_xml.cpp ${_proto_xml_src} LIBS pugixml::pugixml nlohmann_json::nlohmann_json)
target_include_directories(fuzz_xml PRIVATE ${PROJECT_SOURCE_DIR}/proto/include ${PROJECT_SOURCE_DIR}/test/support)

# The other loaders (issue 7.12). Each compiles the loader and what it needs directly, so it is
# instrumented, without proto's wire catalogue (minutes to compile): run like fuzz_xml, e.g.
#   build-fuzz/fuzz/fuzz_world -max_total_time=600 -rss_limit_mb=2048 <scratch> test/fuzz/sim/corpus
set(_proto_loader_src
  ${PROJECT_SOURCE_DIR}/proto/src/error.cpp ${PROJECT_SOURCE_DIR}/proto/src/value.cpp
  ${PROJECT_SOURCE_DIR}/proto/src/text.cpp ${PROJECT_SOURCE_DIR}/proto/src/xml_diagnostics.cpp
  ${PROJECT_SOURCE_DIR}/proto/src/xml_reader.cpp ${PROJECT_SOURCE_DIR}/proto/src/robot_config.cpp)
actionpool_fuzz(fuzz_robot_config SOURCES sim/fuzz_robot_config.cpp ${_proto_loader_src}
  LIBS pugixml::pugixml nlohmann_json::nlohmann_json)
target_include_directories(fuzz_robot_config PRIVATE ${PROJECT_SOURCE_DIR}/proto/include)

actionpool_fuzz(fuzz_world SOURCES sim/fuzz_world.cpp ${_proto_loader_src}
  ${PROJECT_SOURCE_DIR}/hal/sim/src/world.cpp ${PROJECT_SOURCE_DIR}/hal/rtl/src/line_map.cpp
  LIBS pugixml::pugixml nlohmann_json::nlohmann_json)
target_include_directories(fuzz_world PRIVATE ${PROJECT_SOURCE_DIR}/proto/include ${PROJECT_SOURCE_DIR}/hal/sim/include
  ${PROJECT_SOURCE_DIR}/hal/rtl/include ${PROJECT_SOURCE_DIR}/hal/api/include)

find_package(Eigen3 REQUIRED NO_MODULE)
set(_wm ${PROJECT_SOURCE_DIR}/services/worldmodel/src)
actionpool_fuzz(fuzz_worldmodel_input SOURCES worldmodel/fuzz_worldmodel_input.cpp
  ${PROJECT_SOURCE_DIR}/proto/src/error.cpp ${PROJECT_SOURCE_DIR}/proto/src/text.cpp
  ${_wm}/object.cpp ${_wm}/observation.cpp ${_wm}/x3d.cpp ${_wm}/frames.cpp ${_wm}/picture.cpp
  LIBS pugixml::pugixml nlohmann_json::nlohmann_json Eigen3::Eigen)
target_include_directories(fuzz_worldmodel_input PRIVATE ${PROJECT_SOURCE_DIR}/proto/include
  ${PROJECT_SOURCE_DIR}/services/worldmodel/include ${PROJECT_SOURCE_DIR}/hal/api/include ${_wm})
