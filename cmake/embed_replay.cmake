# The replay page (web/replay): bundled with esbuild by web/replay/build.mjs into one HTML template,
# which is compiled into the library as replay_template() so every run can write replay.html.
# web/replay/node_modules comes from `npm ci` (scripts/bootstrap.sh).
set(COHORT_REPLAY_DIR ${PROJECT_SOURCE_DIR}/web/replay)
find_program(COHORT_NODE NAMES node nodejs)
if(NOT COHORT_NODE)
  message(FATAL_ERROR "node (Node.js) is needed to bundle the replay page: run scripts/bootstrap.sh")
endif()
if(NOT EXISTS ${COHORT_REPLAY_DIR}/node_modules/.package-lock.json)
  message(FATAL_ERROR "web/replay/node_modules is missing: run scripts/bootstrap.sh "
                      "(or `npm ci` in web/replay)")
endif()
file(GLOB COHORT_REPLAY_SOURCES CONFIGURE_DEPENDS ${COHORT_REPLAY_DIR}/src/*)
set(COHORT_REPLAY_PAGE ${CMAKE_BINARY_DIR}/generated/replay.template.html)
add_custom_command(
  OUTPUT ${COHORT_REPLAY_PAGE}
  COMMAND ${COHORT_NODE} ${COHORT_REPLAY_DIR}/build.mjs ${COHORT_REPLAY_PAGE}
  WORKING_DIRECTORY ${COHORT_REPLAY_DIR}
  DEPENDS ${COHORT_REPLAY_SOURCES} ${COHORT_REPLAY_DIR}/build.mjs ${COHORT_REPLAY_DIR}/package.json
          ${COHORT_REPLAY_DIR}/package-lock.json ${COHORT_REPLAY_DIR}/node_modules/.package-lock.json
  COMMENT "Bundling the replay page (web/replay)"
  VERBATIM)
set(COHORT_REPLAY_SOURCE ${CMAKE_BINARY_DIR}/generated/replay_template.cpp)
add_custom_command(
  OUTPUT ${COHORT_REPLAY_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DIN=${COHORT_REPLAY_PAGE} -DOUT=${COHORT_REPLAY_SOURCE}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_replay_template.cmake
  DEPENDS ${COHORT_REPLAY_PAGE} ${PROJECT_SOURCE_DIR}/cmake/write_replay_template.cmake
  COMMENT "Embedding the replay page"
  VERBATIM)
# One raw string literal holds the page: clang's -Wpedantic warns past the standard's 64 KiB
# minimum, which both compilers exceed without trouble.
set_source_files_properties(${COHORT_REPLAY_SOURCE} PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:Clang>:-Wno-overlength-strings>")
