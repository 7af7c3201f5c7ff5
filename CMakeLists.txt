cmake_minimum_required(VERSION 3.22)
project(cohort VERSION 0.1.0 LANGUAGES CXX)

# Tests, apps and benchmarks are built only when cohort is the top-level project.
set(COHORT_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(COHORT_TOP_LEVEL ON)
endif()
option(COHORT_BUILD_TESTS "Build cohort's tests" ${COHORT_TOP_LEVEL})
option(COHORT_BUILD_APPS "Build the cohort CLI" ${COHORT_TOP_LEVEL})
option(COHORT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)

# Warnings as errors on our own targets only; no fused multiply-add so results do not depend on
# what the compiler chose to contract (determinism across builds and machines).
add_library(cohort_options INTERFACE)
target_compile_options(cohort_options INTERFACE -Wall -Wextra -Wpedantic -Werror -ffp-contract=off)
if(COHORT_SANITIZE)
  target_compile_options(cohort_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(cohort_options INTERFACE -fsanitize=address,undefined)
endif()

include(cmake/embed_scenarios.cmake)

file(GLOB_RECURSE COHORT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(cohort ${COHORT_SOURCES} ${COHORT_BUILTIN_SOURCE})
add_library(cohort::cohort ALIAS cohort)
# yaml-cpp 0.7's inline node code trips GCC 12's -Wdangling-pointer (a false positive reported at
# the inlining site, so the system-header exemption does not apply): silence it for the readers.
file(GLOB COHORT_YAML_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/*.cpp)
set_source_files_properties(${COHORT_YAML_SOURCES} PROPERTIES COMPILE_OPTIONS "-Wno-dangling-pointer")
target_include_directories(cohort PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                         $<INSTALL_INTERFACE:include>
                                  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cohort PUBLIC yaml-cpp nlohmann_json::nlohmann_json
                             PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX $<BUILD_INTERFACE:cohort_options>)
set_target_properties(cohort PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                        POSITION_INDEPENDENT_CODE ON)

# The distributed runtime (runtime/, docs/distributed.md): only where Cyclone DDS is installed.
option(COHORT_WITH_DDS "Build the DDS runtime (world, agent, launch) when CycloneDDS is found" ON)
set(COHORT_HAVE_DDS OFF)
if(COHORT_WITH_DDS)
  find_package(CycloneDDS QUIET)
  if(CycloneDDS_FOUND)
    set(COHORT_HAVE_DDS ON)
    enable_language(C)  # the C that idlc generates for the message types
    add_subdirectory(runtime)
  else()
    message(STATUS "CycloneDDS not found: building without world/agent/launch")
  endif()
endif()

if(COHORT_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  file(GLOB COHORT_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/cohort/*.cpp)
  if(COHORT_HAVE_DDS)
    file(GLOB COHORT_DDS_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/cohort/dds/*.cpp)
    list(APPEND COHORT_APP_SOURCES ${COHORT_DDS_APP_SOURCES})
  endif()
  add_executable(cohort_cli ${COHORT_APP_SOURCES})
  set_target_properties(cohort_cli PROPERTIES OUTPUT_NAME cohort)
  target_link_libraries(cohort_cli PRIVATE cohort::cohort CLI11::CLI11 cohort_options)
  if(COHORT_HAVE_DDS)
    target_link_libraries(cohort_cli PRIVATE cohort::dds)
    target_compile_definitions(cohort_cli PRIVATE COHORT_HAVE_DDS)
  endif()
endif()

if(COHORT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
