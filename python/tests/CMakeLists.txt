cmake_language(DEFER CALL cohort_label_tests)  # the test tiers (cmake/test_labels.cmake)
# The Python tests (pytest under the interpreter the module was built for), one ctest per file so
# they run in parallel. They need the CLI (its runs are what the module's runs are compared with)
# and the C++ reference program below.
add_executable(cohort_py_reference ${CMAKE_CURRENT_SOURCE_DIR}/reference_values.cpp)
target_link_libraries(cohort_py_reference PRIVATE cohort::cohort cohort_options)

file(GLOB COHORT_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test IN LISTS COHORT_PYTHON_TESTS)
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(
    python.${name}
    PROPERTIES ENVIRONMENT
               "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;COHORT_CLI=$<TARGET_FILE:cohort_cli>;COHORT_REFERENCE=$<TARGET_FILE:cohort_py_reference>;COHORT_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHORT_TEST_OUT=${CMAKE_BINARY_DIR}/test-out/python-${name}")
endforeach()

# pip install . into a fresh venv, offline (docs/python.md).
add_test(NAME python.pip_install
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_install_test.sh ${Python_EXECUTABLE}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/test-out/python-pip)
set_tests_properties(python.pip_install PROPERTIES ENVIRONMENT "PIP_CONFIG_FILE=/dev/null")
