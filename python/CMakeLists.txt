# The Python package: build/python/cohort/ holds the compiled _cohort extension next to the
# pure-Python files, so `PYTHONPATH=build/python python3 -c 'import cohort'` works after a build.
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(COHORT_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/cohort)

file(GLOB COHORT_PYTHON_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(cohort_python MODULE NO_EXTRAS ${COHORT_PYTHON_BINDING_SOURCES})
target_link_libraries(cohort_python PRIVATE cohort::cohort cohort_options)
set_target_properties(cohort_python PROPERTIES OUTPUT_NAME _cohort
                                               LIBRARY_OUTPUT_DIRECTORY ${COHORT_PYTHON_PACKAGE_DIR})

# The package's Python files, copied on every build that changes them. The figure script of
# plot/ joins the package when it exists (cohort.plot imports it from there).
file(GLOB COHORT_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cohort/*.py)
file(GLOB COHORT_FIGURE_SCRIPT CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/plot/cohort_figures.py)
set(COHORT_PYTHON_COPIES)
foreach(file IN LISTS COHORT_PYTHON_FILES COHORT_FIGURE_SCRIPT)
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${COHORT_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${file} ${COHORT_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${file} VERBATIM)
  list(APPEND COHORT_PYTHON_COPIES ${COHORT_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(cohort_python_files ALL DEPENDS ${COHORT_PYTHON_COPIES})
add_dependencies(cohort_python cohort_python_files)

if(COHORT_BUILD_TESTS AND COHORT_BUILD_APPS)
  add_subdirectory(tests)
endif()
