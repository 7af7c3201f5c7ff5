# Precompiled headers for our own targets. nlohmann-json, CLI11, GoogleTest and pybind11 are
# large header-only libraries that most of a target's files include: parsing them once per target
# instead of once per file takes a third or more off a clean build, which a CI machine does twice
# (Release and the sanitizer build). Off with -DCOHORT_PCH=OFF (e.g. to check that every file
# includes what it uses). scripts/lint.sh strips the forced include from the compile commands, so
# clang-tidy sees each file as written.
option(COHORT_PCH "Precompile the large third-party headers of each target" ON)

function(cohort_precompile target)
  if(COHORT_PCH AND NOT CMAKE_DISABLE_PRECOMPILE_HEADERS)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()
