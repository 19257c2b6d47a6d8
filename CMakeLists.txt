cmake_minimum_required(VERSION 3.25)
project(actionpool VERSION 0.1.0 LANGUAGES CXX)

# ActionPool: a mission-level executive for service robots (Taipalus 2010).
# One library target per area; executables are thin mains over them.

option(ACTIONPOOL_BUILD_TESTS "Build the unit, service and scenario tests" ON)
option(ACTIONPOOL_BUILD_BENCH "Build the benchmarks in test/bench" ON)
option(ACTIONPOOL_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(ACTIONPOOL_WERROR "Treat warnings as errors" OFF)
option(ACTIONPOOL_BUILD_FUZZ "Build the libFuzzer targets in test/fuzz (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ActionPoolTargets)

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Areas, lowest layer first: proto knows no service, hal knows no pool.
add_subdirectory(proto)
add_subdirectory(hal)
add_subdirectory(db)
add_subdirectory(services)

if(ACTIONPOOL_BUILD_TESTS OR ACTIONPOOL_BUILD_BENCH OR ACTIONPOOL_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(test)
endif()
