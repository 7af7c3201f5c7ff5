# A project outside cohort that uses the installed package, as any downstream user would:
# find_package(cohort CONFIG REQUIRED) and the imported target cohort::cohort, nothing else.
# Built and run by cmake_export_test.sh against `cmake --install <build> --prefix <dir>`.
cmake_minimum_required(VERSION 3.22)
project(cohort_downstream LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cohort 0.1 CONFIG REQUIRED)
message(STATUS "cohort ${cohort_VERSION} from ${cohort_DIR}")
# The package found must be the installed tree, not a build or source tree.
if(DEFINED COHORT_EXPECTED_PREFIX)
  cmake_path(IS_PREFIX COHORT_EXPECTED_PREFIX "${cohort_DIR}" NORMALIZE from_prefix)
  if(NOT from_prefix)
    message(FATAL_ERROR "found cohort in ${cohort_DIR}, not under ${COHORT_EXPECTED_PREFIX}")
  endif()
  get_target_property(includes cohort::cohort INTERFACE_INCLUDE_DIRECTORIES)
  foreach(dir IN LISTS includes)
    cmake_path(IS_PREFIX COHORT_EXPECTED_PREFIX "${dir}" NORMALIZE inside)
    if(NOT inside)
      message(FATAL_ERROR "cohort::cohort's include directory ${dir} is outside the install prefix")
    endif()
  endforeach()
endif()

add_executable(downstream main.cpp)
target_compile_options(downstream PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(downstream PRIVATE cohort::cohort)
