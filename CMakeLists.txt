cmake_minimum_required(VERSION 3.22)
project(cohort VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)
include(GenerateExportHeader)
include(CMakePackageConfigHelpers)

# Tests, apps and benchmarks are built only when cohort is the top-level project.
option(COHORT_BUILD_TESTS "Build cohort's tests" ${PROJECT_IS_TOP_LEVEL})
option(COHORT_BUILD_APPS "Build the cohort CLI" ${PROJECT_IS_TOP_LEVEL})
option(BUILD_SHARED_LIBS "Build libcohort as a shared library (the default is static)" OFF)
option(COHORT_INSTALL "Install the library, its headers, the CLI and the CMake package" ${PROJECT_IS_TOP_LEVEL})
option(COHORT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COHORT_FUZZ "Build the libFuzzer target on the scenario loader (clang; implies COHORT_SANITIZE)" OFF)
if(COHORT_FUZZ)
  set(COHORT_SANITIZE ON)
endif()

# The Python module (python/): on by default at top level when pybind11 and a Python 3 with its
# headers are found, and not in the sanitizer build (the interpreter is not instrumented). Debian's
# pybind11 and numpy are for Debian's own interpreter, so that one is preferred when present.
set(COHORT_PYTHON_DEFAULT OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT COHORT_SANITIZE)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the cohort module")
  endif()
  find_package(Python 3.8 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    set(COHORT_PYTHON_DEFAULT ON)
  endif()
endif()
option(COHORT_BUILD_PYTHON "Build the cohort Python module (needs pybind11)" ${COHORT_PYTHON_DEFAULT})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# An installed CLI finds an installed shared libcohort next to it (bin/../lib).
file(RELATIVE_PATH COHORT_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${COHORT_BIN_TO_LIB}")

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
# fmt's Dragonbox gives the digits of the CSV numbers (src/io/shortest_number.cpp), header-only
# and private, so nothing of it reaches the library's users.
find_package(fmt 9 REQUIRED)

# Warnings as errors on our own targets only; no fused multiply-add so results do not depend on
# what the compiler chose to contract (determinism across builds and machines).
add_library(cohort_options INTERFACE)
target_compile_options(cohort_options INTERFACE -Wall -Wextra -Wpedantic -Werror -ffp-contract=off)
if(COHORT_SANITIZE)
  target_compile_options(cohort_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(cohort_options INTERFACE -fsanitize=address,undefined)
endif()
if(COHORT_FUZZ)
  # Coverage instrumentation for libFuzzer on everything of ours the target reaches.
  target_compile_options(cohort_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

include(cmake/test_labels.cmake)
include(cmake/embed_scenarios.cmake)
include(cmake/embed_replay.cmake)

file(GLOB_RECURSE COHORT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(cohort ${COHORT_SOURCES} ${COHORT_BUILTIN_SOURCE} ${COHORT_REPLAY_SOURCE})
add_library(cohort::cohort ALIAS cohort)
# yaml-cpp 0.7's inline node code trips GCC 12's -Wdangling-pointer (a false positive reported at
# the inlining site, so the system-header exemption does not apply): silence it for the readers.
file(GLOB COHORT_YAML_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/*.cpp)
set_source_files_properties(${COHORT_YAML_SOURCES} PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-dangling-pointer>")
# cohort/export.hpp: COHORT_API marks what a shared libcohort exports (everything else stays
# hidden); a static build defines COHORT_STATIC_DEFINE for itself and its users, so it is empty.
set(COHORT_GENERATED_INCLUDE ${CMAKE_BINARY_DIR}/generated/include)
generate_export_header(cohort BASE_NAME cohort EXPORT_MACRO_NAME COHORT_API
                       EXPORT_FILE_NAME ${COHORT_GENERATED_INCLUDE}/cohort/export.hpp)
if(NOT BUILD_SHARED_LIBS)
  target_compile_definitions(cohort PUBLIC COHORT_STATIC_DEFINE)
endif()
target_include_directories(cohort PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                         $<BUILD_INTERFACE:${COHORT_GENERATED_INCLUDE}>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                  PRIVATE ${PROJECT_SOURCE_DIR}/src)
# nlohmann::json is in the public headers (the summary and replay data); yaml-cpp and Eigen are
# not. Eigen and fmt are header-only, so nothing of it reaches a static library's users either.
target_link_libraries(cohort PUBLIC nlohmann_json::nlohmann_json
                             PRIVATE yaml-cpp $<BUILD_INTERFACE:Eigen3::Eigen> OpenMP::OpenMP_CXX
                                     $<BUILD_INTERFACE:fmt::fmt-header-only>
                                     $<BUILD_INTERFACE:cohort_options>)
set_target_properties(cohort PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                        POSITION_INDEPENDENT_CODE ON
                                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

# run.h5 (`--format hdf5`, docs/performance.md "Writing results") through libhdf5's C API. ON by
# default and then required: a missing libhdf5 fails here, not at run time. OFF builds without
# it, and `--format hdf5` is refused with a message saying so.
option(COHORT_WITH_HDF5 "Write run.h5 (--format hdf5) with libhdf5 (Debian: libhdf5-dev)" ON)
if(COHORT_WITH_HDF5)
  enable_language(C)  # FindHDF5 asks the C wrapper h5cc
  find_package(HDF5 COMPONENTS C)
  if(NOT HDF5_FOUND)
    message(FATAL_ERROR "COHORT_WITH_HDF5 is ON but libhdf5 was not found: install libhdf5-dev "
                        "(scripts/bootstrap.sh does) or configure with -DCOHORT_WITH_HDF5=OFF "
                        "to build without --format hdf5")
  endif()
  # Executables (the CLI, the tests) link libhdf5's static archive where there is one (Debian's
  # libhdf5-dev ships it): the shared libhdf5 brings some 35 libraries (curl, TLS, Kerberos, LDAP,
  # for drivers cohort never uses) whose loading and relocation cost ~25 ms at every start of
  # `cohort`, a sixth of a small run (docs/performance.md "The small end"). The archive is not
  # position-independent, so shared objects (a shared libcohort, the Python module) and an
  # installed package's users link the shared libhdf5 as before.
  string(REGEX REPLACE "\\.so$" ".a" COHORT_HDF5_ARCHIVE "${HDF5_C_LIBRARY_hdf5}")
  find_library(COHORT_SZIP_LIBRARY sz)
  find_package(ZLIB)
  if(HDF5_C_LIBRARY_hdf5 MATCHES "\\.so$" AND EXISTS "${COHORT_HDF5_ARCHIVE}" AND COHORT_SZIP_LIBRARY
     AND ZLIB_FOUND)
    set(exe "$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>")
    target_include_directories(cohort SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
    target_compile_definitions(cohort PRIVATE ${HDF5_DEFINITIONS})
    target_link_libraries(cohort PRIVATE
                          "$<BUILD_INTERFACE:$<$<NOT:${exe}>:HDF5::HDF5>>"
                          "$<BUILD_INTERFACE:$<${exe}:${COHORT_HDF5_ARCHIVE}>>"
                          "$<BUILD_INTERFACE:$<${exe}:${COHORT_SZIP_LIBRARY}>>"
                          "$<BUILD_INTERFACE:$<${exe}:ZLIB::ZLIB>>"
                          "$<BUILD_INTERFACE:$<${exe}:${CMAKE_DL_LIBS}>>"
                          "$<BUILD_INTERFACE:$<${exe}:m>>"
                          "$<INSTALL_INTERFACE:HDF5::HDF5>")
  else()
    target_link_libraries(cohort PRIVATE HDF5::HDF5)
  endif()
  target_compile_definitions(cohort PRIVATE COHORT_HAVE_HDF5=1)
endif()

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
  # The command line as a library (cohort::cli, apps/cohort/include/cohort/cli.hpp): the cohort
  # executable is main.cpp over it (over all of it but the DDS commands when DDS is built, below),
  # and a user's project gets the same CLI with its own laws registered
  # (examples/custom_controller). Always static: it is linked into one executable.
  set(COHORT_FIGURES_SCRIPT ${PROJECT_SOURCE_DIR}/plot/cohort_figures.py)
  file(GLOB COHORT_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/cohort/*.cpp)
  list(REMOVE_ITEM COHORT_APP_SOURCES ${PROJECT_SOURCE_DIR}/apps/cohort/main.cpp
                                      ${PROJECT_SOURCE_DIR}/apps/cohort/cli.cpp)
  # The commands' sources, compiled once for the library and for the cohort executable.
  add_library(cohort_cli_objects OBJECT ${COHORT_APP_SOURCES})
  set_target_properties(cohort_cli_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(cohort_cli_objects PUBLIC ${PROJECT_SOURCE_DIR}/apps/cohort/include)
  target_link_libraries(cohort_cli_objects PRIVATE cohort::cohort CLI11::CLI11 cohort_options)
  target_compile_definitions(cohort_cli_objects PRIVATE COHORT_FIGURES_SOURCE="${COHORT_FIGURES_SCRIPT}"
                             COHORT_FIGURES_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/cohort")
  set(COHORT_CLI_SOURCES ${PROJECT_SOURCE_DIR}/apps/cohort/cli.cpp $<TARGET_OBJECTS:cohort_cli_objects>)
  if(COHORT_HAVE_DDS)
    file(GLOB COHORT_DDS_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/cohort/dds/*.cpp)
  endif()
  add_library(cohort_cli_lib STATIC ${COHORT_CLI_SOURCES} ${COHORT_DDS_APP_SOURCES})
  add_library(cohort::cli ALIAS cohort_cli_lib)
  set_target_properties(cohort_cli_lib PROPERTIES OUTPUT_NAME cohort_cli EXPORT_NAME cli
                                                  POSITION_INDEPENDENT_CODE ON)
  target_include_directories(cohort_cli_lib PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/apps/cohort/include>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # CLI11 is header-only and only in the library's sources: nothing of it reaches the users.
  target_link_libraries(cohort_cli_lib PUBLIC cohort::cohort
                                       PRIVATE $<BUILD_INTERFACE:CLI11::CLI11> $<BUILD_INTERFACE:cohort_options>)
  target_compile_definitions(cohort_cli_lib PRIVATE COHORT_VERSION="${PROJECT_VERSION}")
  if(COHORT_HAVE_DDS)
    target_link_libraries(cohort_cli_lib PRIVATE cohort::dds)
    target_compile_definitions(cohort_cli_lib PRIVATE COHORT_HAVE_DDS)
    # cohort itself runs every command but the DDS ones, and becomes cohort-dds (the whole CLI,
    # cohort::cli's main) for those, so that run, sweep, bench and validate start without
    # loading the DDS library and its chain (docs/performance.md, "What bounds the small end").
    add_library(cohort_cli_local STATIC ${COHORT_CLI_SOURCES})
    target_include_directories(cohort_cli_local PUBLIC ${PROJECT_SOURCE_DIR}/apps/cohort/include)
    target_link_libraries(cohort_cli_local PUBLIC cohort::cohort PRIVATE CLI11::CLI11 cohort_options)
    target_compile_definitions(cohort_cli_local PRIVATE COHORT_VERSION="${PROJECT_VERSION}"
                               COHORT_DDS_EXECUTABLE="cohort-dds")
    add_executable(cohort_dds_cli ${PROJECT_SOURCE_DIR}/apps/cohort/main.cpp)
    set_target_properties(cohort_dds_cli PROPERTIES OUTPUT_NAME cohort-dds)
    target_link_libraries(cohort_dds_cli PRIVATE cohort::cli cohort_options)
    add_executable(cohort_cli ${PROJECT_SOURCE_DIR}/apps/cohort/main.cpp)
    target_link_libraries(cohort_cli PRIVATE cohort_cli_local cohort_options)
    add_dependencies(cohort_cli cohort_dds_cli)
  else()
    add_executable(cohort_cli ${PROJECT_SOURCE_DIR}/apps/cohort/main.cpp)
    target_link_libraries(cohort_cli PRIVATE cohort::cli cohort_options)
  endif()
  set_target_properties(cohort_cli PROPERTIES OUTPUT_NAME cohort)
  # The figure script (`cohort plot`, `run --plots`) goes next to the binary: bin/../share/cohort;
  # an installed tree's copy and then the source tree's are the fallbacks (a user's own CLI lives
  # in its own build tree).
  set(COHORT_FIGURES_COPY ${CMAKE_BINARY_DIR}/share/cohort/cohort_figures.py)
  add_custom_command(OUTPUT ${COHORT_FIGURES_COPY}
                     COMMAND ${CMAKE_COMMAND} -E copy ${COHORT_FIGURES_SCRIPT} ${COHORT_FIGURES_COPY}
                     DEPENDS ${COHORT_FIGURES_SCRIPT}
                     COMMENT "Copying the figure script to share/cohort")
  set(COHORT_SWEEP_FIGURES_COPY ${CMAKE_BINARY_DIR}/share/cohort/cohort_sweep_figures.py)
  add_custom_command(OUTPUT ${COHORT_SWEEP_FIGURES_COPY}
                     COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/plot/cohort_sweep_figures.py
                             ${COHORT_SWEEP_FIGURES_COPY}
                     DEPENDS ${PROJECT_SOURCE_DIR}/plot/cohort_sweep_figures.py
                     COMMENT "Copying the sweep figure script to share/cohort")
  add_custom_target(cohort_figures_script ALL DEPENDS ${COHORT_FIGURES_COPY} ${COHORT_SWEEP_FIGURES_COPY})
  add_dependencies(cohort_cli cohort_figures_script)
  if(TARGET cohort_dds_cli)
    add_dependencies(cohort_dds_cli cohort_figures_script)
  endif()
endif()

if(COHORT_INSTALL)
  include(cmake/install.cmake)
endif()

if(COHORT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(COHORT_FUZZ)
  add_subdirectory(fuzz)
endif()

if(COHORT_BUILD_PYTHON AND COHORT_SANITIZE)
  # A sanitized extension cannot load into an interpreter that is not (the runtime must come
  # first): the sanitizer build tests the library through the C++ suites only.
  message(STATUS "cohort: the Python module is not built with COHORT_SANITIZE")
elseif(COHORT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
