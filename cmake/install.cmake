# Installs libcohort, its public headers (include/cohort/** and the generated cohort/export.hpp),
# the CMake package (find_package(cohort CONFIG) gives cohort::cohort), and, when built, the CLI
# with its figure script, and the command line as a library (cohort::cli). The built-in scenarios and the replay page are compiled into the
# library, so an installed tree needs nothing from the source tree.
set(COHORT_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/cohort)

install(TARGETS cohort EXPORT cohortTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/cohort ${COHORT_GENERATED_INCLUDE}/cohort
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
# The command line as a library (cohort::cli, cohort/cli.hpp) and, with DDS, the runtime it links.
if(COHORT_BUILD_APPS)
  install(TARGETS cohort_cli_lib EXPORT cohortTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ${PROJECT_SOURCE_DIR}/apps/cohort/include/cohort/cli.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cohort)
  if(COHORT_HAVE_DDS)
    install(TARGETS cohort_dds cohort_msgs EXPORT cohortTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
endif()
set(COHORT_CLI ${COHORT_BUILD_APPS})
set(COHORT_DDS ${COHORT_HAVE_DDS})
install(EXPORT cohortTargets NAMESPACE cohort:: DESTINATION ${COHORT_CMAKE_INSTALL_DIR})

# What the package must find for its users: nlohmann_json always (public headers); yaml-cpp and
# OpenMP only for a static libcohort, whose users link them.
set(COHORT_SHARED ${BUILD_SHARED_LIBS})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/cohortConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cohortConfig.cmake
                              INSTALL_DESTINATION ${COHORT_CMAKE_INSTALL_DIR})
# 0.x: a minor version may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cohortConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cohortConfig.cmake ${CMAKE_BINARY_DIR}/cohortConfigVersion.cmake
        DESTINATION ${COHORT_CMAKE_INSTALL_DIR})

if(COHORT_BUILD_APPS)
  install(FILES ${PROJECT_SOURCE_DIR}/plot/cohort_sweep_figures.py DESTINATION ${CMAKE_INSTALL_DATADIR}/cohort)
  install(TARGETS cohort_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # cohort becomes cohort-dds, next to it, for the DDS commands (world, agent, launch, ...).
  if(TARGET cohort_dds_cli)
    install(TARGETS cohort_dds_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  # `cohort plot` looks for the script in bin/../share/cohort (plot_command.cpp).
  install(FILES ${COHORT_FIGURES_SCRIPT} DESTINATION ${CMAKE_INSTALL_DATADIR}/cohort)
endif()
