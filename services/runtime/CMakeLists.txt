# The service runtime (SPEC §3, §4): the event loop every service's state lives on, robot time,
# the node (ROUTER + PUB), the Lazy Pirate client, Clone-pattern subscriptions, heartbeats and
# liveness, structured logs. Every service links it; ZeroMQ stays inside its .cpp files.
find_package(cppzmq REQUIRED)
file(GLOB _runtime_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
actionpool_library(runtime
  SOURCES ${_runtime_src}
  PUBLIC_DEPS actionpool::proto actionpool::hal_api Threads::Threads
  PRIVATE_DEPS cppzmq)
target_include_directories(actionpool_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
