# Shared compile settings for every ActionPool target.
add_library(actionpool_warnings INTERFACE)
add_library(actionpool::warnings ALIAS actionpool_warnings)
target_compile_options(actionpool_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wformat=2
  $<$<BOOL:${ACTIONPOOL_WERROR}>:-Werror>)
if(ACTIONPOOL_SANITIZE)
  target_compile_options(actionpool_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(actionpool_warnings INTERFACE -fsanitize=address,undefined)
endif()

# actionpool_library(NAME area_name SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# Creates library actionpool_<NAME> with alias actionpool::<NAME>, public headers in ./include.
function(actionpool_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_SOURCES)  # headers only, so far
    add_library(actionpool_${name} INTERFACE)
    add_library(actionpool::${name} ALIAS actionpool_${name})
    target_include_directories(actionpool_${name} INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
    target_link_libraries(actionpool_${name} INTERFACE ${ARG_PUBLIC_DEPS})
    return()
  endif()
  add_library(actionpool_${name} STATIC ${ARG_SOURCES})
  add_library(actionpool::${name} ALIAS actionpool_${name})
  target_include_directories(actionpool_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(actionpool_${name}
    PUBLIC ${ARG_PUBLIC_DEPS}
    PRIVATE actionpool::warnings ${ARG_PRIVATE_DEPS})
  set_target_properties(actionpool_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# Third-party headers are included as system headers so their warnings do not drown ours.
function(actionpool_system_includes target)
  get_target_property(_inc ${target} INTERFACE_INCLUDE_DIRECTORIES)
  if(_inc)
    set_target_properties(${target} PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_inc}")
  endif()
endfunction()
