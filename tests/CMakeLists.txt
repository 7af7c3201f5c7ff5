cmake_language(DEFER CALL cohort_label_tests)  # the test tiers (cmake/test_labels.cmake)
find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary for the unit and conformance suites: tests/unit/<module>_test.cpp, one file per
# module of src/ (flat, as the modules' names do not collide).
file(GLOB_RECURSE COHORT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
add_executable(cohort_tests ${COHORT_TEST_SOURCES})
target_link_libraries(cohort_tests PRIVATE cohort::cohort Eigen3::Eigen GTest::gtest GTest::gtest_main
                                           cohort_options)
target_include_directories(cohort_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(cohort_tests PRIVATE COHORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(cohort_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

if(COHORT_BUILD_APPS)
  # Every built-in scenario must meet its own `expect:` block.
  file(GLOB COHORT_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
  foreach(file IN LISTS COHORT_SCENARIOS)
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME scenario.${name}
             COMMAND $<TARGET_FILE:cohort_cli> run ${name} --check --quiet
                     --out ${CMAKE_BINARY_DIR}/test-out/${name})
  endforeach()
  # CLI behaviour: exit codes, messages, determinism of the written files.
  file(GLOB COHORT_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.sh)
  foreach(script IN LISTS COHORT_CLI_TESTS)
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:cohort_cli>
                                      ${CMAKE_BINARY_DIR}/test-out/cli-${name})
    set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "COHORT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
  # replay.html in headless Chromium (Debian's, driven by playwright-core from web/replay).
  add_test(NAME replay.browser
           COMMAND ${COHORT_NODE} --test ${PROJECT_SOURCE_DIR}/web/replay/test/replay.test.mjs)
  set_tests_properties(replay.browser PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "COHORT=$<TARGET_FILE:cohort_cli>;COHORT_TEST_OUT=${CMAKE_BINARY_DIR}/test-out/replay-browser;PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1")
  # The figures (plot/cohort_figures.py, `cohort plot`, `run --plots`), with the Python the CLI
  # runs by default (Debian's, which has python3-matplotlib).
  add_test(NAME figures.script
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/figures/figures_test.py
                   $<TARGET_FILE:cohort_cli> ${CMAKE_BINARY_DIR}/test-out/figures)
  # The figures of a sweep (plot/cohort_sweep_figures.py through `cohort plot SWEEP_DIR`).
  add_test(NAME figures.sweep
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/figures/sweep_figures_test.py
                   $<TARGET_FILE:cohort_cli> ${CMAKE_BINARY_DIR}/test-out/figures-sweep)
endif()

# The distributed runtime over DDS (docs/distributed.md): each test on a DDS domain of its own
# (and a discovery tag of its own, set by tests/dds/lib.sh).
if(COHORT_BUILD_APPS AND COHORT_HAVE_DDS)
  set(COHORT_DDS_TESTS
      "lockstep_test\;formation_containment_sine\;11"
      "lockstep_test\;rescue_mission\;12"
      "lockstep_test\;reconfiguration\;15"
      "kill_test\;kill_reconfigure\;13"
      "cleanup_test\;formation_containment_sine\;14"
      "netns_test\;formation_containment_sine\;16"
      "topics_test\;formation_containment_sine\;17"
      # The local-minimum escape and the safety filter over DDS (the filter alone keeps (5)).
      "lockstep_test\;concave_trap\;18"
      "lockstep_test\;apf_single_agent\;19\;safety.filter=cbf\;apf.enabled=false"
      # Trust and security (docs/security.md): isolation of runs, forged samples, ids as topics.
      "isolation_test\;formation_containment_sine\;20"
      "rogue_test\;formation_containment_sine\;21"
      "ids_test\;topic_ids\;22"
      "security_test\;formation_containment_sine\;23"
      # A free-running run's staleness and latency, in summary.json and on the console.
      "freerun_test\;formation_containment_sine\;24"
      # The filter running free: (5)-(6) kept at 5x real time, and commands that outlive the
      # delay their filter allowed for stop the robot.
      "filter_freerun_test\;apf_single_agent\;25")
  foreach(entry IN LISTS COHORT_DDS_TESTS)
    list(GET entry 0 script)
    list(GET entry 1 scenario)
    list(GET entry 2 domain)
    list(LENGTH entry count)
    set(sets "")
    if(count GREATER 3)
      list(SUBLIST entry 3 -1 sets)
    endif()
    add_test(NAME dds.${script}.${scenario}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/${script}.sh $<TARGET_FILE:cohort_cli>
                     ${CMAKE_BINARY_DIR}/test-out/dds-${script}-${scenario} ${domain} ${scenario}
                     ${sets})
    # 77: skipped (netns_test where the kernel refuses network namespaces).
    set_tests_properties(dds.${script}.${scenario} PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  endforeach()
endif()

# ROS 2 without ROS 2: a Fast DDS program (ROS 2's default middleware, Debian's libfastrtps-dev
# and fastddsgen) reads poses, states, rt/clock and rt/tf of a lockstep launch with ROS 2's QoS and
# drives an external agent (docs/distributed.md, "ROS 2"). Not in the sanitizer build: the peer is
# Fast DDS's code, not ours, and the external agent's path is also the security test's.
if(COHORT_BUILD_APPS AND COHORT_HAVE_DDS AND NOT COHORT_SANITIZE)
  find_package(fastrtps QUIET)
  if(fastrtps_FOUND)
    add_subdirectory(dds/fastdds)
  else()
    message(STATUS "Fast DDS (fastrtps) not found: no Fast DDS interoperability test")
  endif()
  if(TARGET cohort_fastdds_peer)
    add_test(NAME dds.fastdds_test
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/fastdds_test.sh $<TARGET_FILE:cohort_cli>
                     ${CMAKE_BINARY_DIR}/test-out/dds-fastdds 30 $<TARGET_FILE:cohort_fastdds_peer>)
    set_tests_properties(dds.fastdds_test PROPERTIES TIMEOUT 300)
  endif()
endif()

# The ROS 2 interface package's .msg files against the runtime's IDL, field by field.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  file(GLOB_RECURSE COHORT_ROS_IDL CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dds/fastdds/idl/*.idl)
  file(GLOB COHORT_RUNTIME_IDL CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/dds/idl/*.idl)
  add_test(NAME ros2.msg_idl
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/ros2/msg_idl.py check
                   ${PROJECT_SOURCE_DIR}/ros2/cohort_msgs/msg cohort_msgs ${COHORT_RUNTIME_IDL}
                   ${COHORT_ROS_IDL})
endif()

# What goes on the wire (type names, ROS 2's CDR for PoseStamped, the codec): needs no ROS 2.
if(COHORT_HAVE_DDS)
  add_executable(cohort_dds_tests ${CMAKE_CURRENT_SOURCE_DIR}/dds/wire_test.cpp)
  target_link_libraries(cohort_dds_tests PRIVATE cohort::dds cohort_msgs GTest::gtest
                                                 GTest::gtest_main cohort_options)
  target_include_directories(cohort_dds_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
  # One label only: gtest_discover_tests (CMake < 3.30) splits a list given in PROPERTIES.
  gtest_discover_tests(cohort_dds_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()

# Zero heap allocations in the step, counted by a replaced operator new (its own binary). Not
# under the sanitizers, which replace the allocator themselves.
if(NOT COHORT_SANITIZE)
  add_executable(cohort_alloc_tests ${CMAKE_CURRENT_SOURCE_DIR}/alloc/no_alloc_test.cpp)
  target_link_libraries(cohort_alloc_tests PRIVATE cohort::cohort GTest::gtest GTest::gtest_main
                                                   cohort_options)
  gtest_discover_tests(cohort_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()

# The installed package: a separate project (tests/cmake_export) found with find_package(cohort)
# in a scratch install of this build, then run. Not under the sanitizers, whose flags the
# package does not carry to its users.
if(COHORT_INSTALL AND COHORT_BUILD_APPS AND NOT COHORT_SANITIZE)
  add_test(NAME package.cmake_export
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/cmake_export_test.sh
                   ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/test-out/cmake-export
                   ${CMAKE_GENERATOR} ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_COMPILER_LAUNCHER}")
  set_tests_properties(package.cmake_export PROPERTIES TIMEOUT 600)
  # examples/custom_controller: a user's own law and command line (cohort::cli) on the package.
  add_test(NAME package.custom_controller
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/custom_controller_test.sh
                   ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/test-out/custom-controller
                   ${CMAKE_GENERATOR} ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_COMPILER_LAUNCHER}"
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(package.custom_controller PROPERTIES TIMEOUT 600
                                                         FIXTURES_SETUP custom_controller)
  # Its law over DDS: lockstep launch of the example's own CLI equals its run, byte for byte.
  if(COHORT_HAVE_DDS)
    add_test(NAME dds.lockstep_test.custom_controller
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds/lockstep_test.sh
                     ${CMAKE_BINARY_DIR}/test-out/custom-controller/build/my_cohort
                     ${CMAKE_BINARY_DIR}/test-out/dds-lockstep-custom-controller 37
                     ${PROJECT_SOURCE_DIR}/examples/custom_controller/distance_pentagon.yaml
                     duration=5)
    set_tests_properties(dds.lockstep_test.custom_controller PROPERTIES TIMEOUT 600
                                                                   FIXTURES_REQUIRED custom_controller)
  endif()
endif()
