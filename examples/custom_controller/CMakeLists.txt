# A project of its own that uses the installed cohort package: one control law of its own and a
# full cohort command line (cohort::cli) that knows it.
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<cohort's install prefix>
#   cmake --build build
#   build/my_cohort run distance_pentagon.yaml --check
cmake_minimum_required(VERSION 3.22)
project(custom_controller LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cohort 0.1 CONFIG REQUIRED)
if(NOT TARGET cohort::cli)
  message(FATAL_ERROR "this cohort package was built without its command line (cohort::cli)")
endif()

add_executable(my_cohort main.cpp distance_formation.cpp)
target_compile_options(my_cohort PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(my_cohort PRIVATE cohort::cli)
