# services/gateway: the REST gateway (SPEC §5) — a client of every other service over the wire,
# serving /api/v1, the SSE event stream, /healthz, /metrics and the dashboard (web/).
# httplib.h stays inside src/ (its <resolv.h> breaks Eigen: STYLE.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB _gateway_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(gateway
  SOURCES ${_gateway_src}
  PUBLIC_DEPS actionpool::proto actionpool::runtime actionpool::diagram
  PRIVATE_DEPS PkgConfig::HTTPLIB)
target_include_directories(actionpool_gateway PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

add_executable(actionpool-gateway main.cpp)
target_link_libraries(actionpool-gateway PRIVATE actionpool::gateway actionpool::warnings)
set_target_properties(actionpool-gateway PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
