# Test tiers: ctest labels, so that `ctest -L unit` is a quick developer loop while a plain
# `ctest` (test.sh, CI) still runs everything.
#
#   unit      the GoogleTest suites (cohort_tests, cohort_alloc_tests, cohort_dds_tests' wire tests)
#   scenario  every built-in scenario against its `expect:` block (scenario.<name>)
#   cli       the CLI scripts, tests/cli/*_test.sh (cli.<name>)
#   python    the Python module's tests (python.<name>)
#   browser   replay.html in headless Chromium (replay.browser)
#   figures   the figure script (figures.script)
#   dds       the distributed runtime over Cyclone DDS, processes talking (dds.<script>.<scenario>)
#   package   a downstream project against the installed tree (package.cmake_export)
#   slow      what takes more than about 15 s on its own on an idle 2-core machine
#
# GoogleTest cases get theirs from gtest_discover_tests(... PROPERTIES LABELS ...); every other
# test gets the labels of each rule below whose pattern matches its name. A test that matches no
# rule (and has no LABELS of its own) stops the configure, so no test falls outside the tiers unnoticed.
set(COHORT_TEST_LABEL_RULES
    "^scenario\\.=scenario"
    "^cli\\.=cli"
    "^cli\\.safety_sweep_test$=slow"
    "^python\\.=python"
    "^replay\\.browser$=browser,slow"
    "^figures\\.=figures,slow"
    "^dds\\.=dds,slow"
    "^package\\.=package"
    "^ros2\\.=unit")

# Labels every test of the calling directory by COHORT_TEST_LABEL_RULES. Called at the end of the
# directory: `cmake_language(DEFER CALL cohort_label_tests)` at its top, so tests added anywhere
# in the file are covered (set_tests_properties only reaches tests of its own directory).
function(cohort_label_tests)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(test IN LISTS tests)
    get_test_property(${test} LABELS labels)  # labels given where the test is added stay
    if(NOT labels)
      set(labels "")
    endif()
    foreach(rule IN LISTS COHORT_TEST_LABEL_RULES)
      string(FIND "${rule}" "=" split REVERSE)
      string(SUBSTRING "${rule}" 0 ${split} pattern)
      math(EXPR from "${split} + 1")
      string(SUBSTRING "${rule}" ${from} -1 rule_labels)
      if(test MATCHES "${pattern}")
        string(REPLACE "," ";" rule_labels "${rule_labels}")
        list(APPEND labels ${rule_labels})
      endif()
    endforeach()
    if(NOT labels)
      message(FATAL_ERROR "test ${test} has no label: give it a name that a rule of "
                          "COHORT_TEST_LABEL_RULES (cmake/test_labels.cmake) matches, or add a rule")
    endif()
    set_tests_properties(${test} PROPERTIES LABELS "${labels}")
  endforeach()
endfunction()
