# Built-in scenarios are compiled into the library so `cohort run NAME` works from any folder.
# Each scenarios/*.yaml becomes one entry {name, path, text} in a generated source file.
file(GLOB COHORT_SCENARIO_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
list(SORT COHORT_SCENARIO_FILES)
set(COHORT_BUILTIN_SOURCE ${CMAKE_BINARY_DIR}/generated/builtin_scenarios.cpp)
add_custom_command(
  OUTPUT ${COHORT_BUILTIN_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DOUT=${COHORT_BUILTIN_SOURCE} -DROOT=${PROJECT_SOURCE_DIR}
          "-DFILES=${COHORT_SCENARIO_FILES}" -P ${PROJECT_SOURCE_DIR}/cmake/write_builtin_scenarios.cmake
  DEPENDS ${COHORT_SCENARIO_FILES} ${PROJECT_SOURCE_DIR}/cmake/write_builtin_scenarios.cmake
  COMMENT "Embedding built-in scenarios"
  VERBATIM)
