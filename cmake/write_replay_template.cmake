# Script mode: writes OUT, a C++ source returning the bundled replay page IN as replay_template().
# The page is split into raw string pieces of at most 60000 bytes (well inside what compilers take
# for one literal), concatenated by the compiler.
file(READ ${IN} text)
string(FIND "${text}" ")cohort_html\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw string delimiter )cohort_html\"")
endif()
string(LENGTH "${text}" length)
set(body "// Generated from web/replay by cmake/write_replay_template.cmake; do not edit.\n#include \"cohort/io/replay.hpp\"\n\nnamespace cohort {\n\nstd::string_view replay_template() {\n  static constexpr char kPage[] =\n")
set(offset 0)
while(offset LESS length)
  string(SUBSTRING "${text}" ${offset} 60000 piece)
  string(APPEND body "      R\"cohort_html(${piece})cohort_html\"\n")
  math(EXPR offset "${offset} + 60000")
endwhile()
string(APPEND body "      \"\";\n  return {kPage, sizeof kPage - 1};\n}\n\n}  // namespace cohort\n")
file(WRITE ${OUT}.tmp "${body}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
