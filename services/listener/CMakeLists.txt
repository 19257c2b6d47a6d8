# The listener service (node "listener"): the Event Listener runtime, its EL kinds, the world-model
# replica it evaluates on, and the calls to pools and perception it makes.
actionpool_library(listener_service
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/listener_service.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/el_kinds.cpp
  PUBLIC_DEPS actionpool::runtime actionpool::proto)

add_executable(actionpool-listener main.cpp)
target_link_libraries(actionpool-listener PRIVATE actionpool::listener_service actionpool::warnings)
set_target_properties(actionpool-listener PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
