# The distributed runtime: one process per robot over Eclipse Cyclone DDS (docs/distributed.md).
# Built only when CycloneDDS is found; a thin layer over the cohort library.

# The message types, compiled from IDL by idlc into C types and topic descriptors (final
# extensibility: plain XCDR1, what rmw_cyclonedds_cpp reads and writes for ROS 2 messages).
set(COHORT_IDL_DIR ${PROJECT_SOURCE_DIR}/dds/idl)
idlc_generate(TARGET cohort_msgs_idl
              FILES ${COHORT_IDL_DIR}/builtin_interfaces.idl ${COHORT_IDL_DIR}/std_msgs.idl
                    ${COHORT_IDL_DIR}/geometry_msgs.idl ${COHORT_IDL_DIR}/cohort_msgs.idl
                    ${COHORT_IDL_DIR}/rosgraph_msgs.idl ${COHORT_IDL_DIR}/tf2_msgs.idl
              INCLUDES ${COHORT_IDL_DIR}
              DEFAULT_EXTENSIBILITY final)
# Generated C: compiled once into a library of its own, without the project's warnings-as-errors.
get_target_property(COHORT_MSGS_SOURCES cohort_msgs_idl INTERFACE_SOURCES)
get_target_property(COHORT_MSGS_INCLUDES cohort_msgs_idl INTERFACE_INCLUDE_DIRECTORIES)
add_library(cohort_msgs STATIC ${COHORT_MSGS_SOURCES})
add_dependencies(cohort_msgs cohort_msgs_idl_generate)
target_include_directories(cohort_msgs PUBLIC $<BUILD_INTERFACE:${COHORT_MSGS_INCLUDES}>)
target_link_libraries(cohort_msgs PUBLIC CycloneDDS::ddsc)
set_target_properties(cohort_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB COHORT_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cohort_dds STATIC ${COHORT_DDS_SOURCES})
add_library(cohort::dds ALIAS cohort_dds)
target_include_directories(cohort_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cohort_dds PUBLIC cohort::cohort
                                 PRIVATE cohort_msgs $<BUILD_INTERFACE:cohort_options>)
# Installed (archives only, cmake/install.cmake) because the installed cohort::cli links them;
# their headers stay private.
set_target_properties(cohort_dds PROPERTIES EXPORT_NAME dds)
set_target_properties(cohort_msgs PROPERTIES EXPORT_NAME dds_msgs)

# DDS Security (docs/security.md): Cyclone's authentication, access control and cryptography
# plugins. Debian's libddsc0debian keeps them in a private folder, so the runtime names them by
# full path; elsewhere Cyclone finds them by name on the library path.
find_library(COHORT_DDS_SECURITY_AUTH NAMES dds_security_auth
             PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian NO_DEFAULT_PATH)
if(COHORT_DDS_SECURITY_AUTH)
  get_filename_component(COHORT_DDS_SECURITY_DIR ${COHORT_DDS_SECURITY_AUTH} DIRECTORY)
  target_compile_definitions(cohort_dds PRIVATE COHORT_DDS_SECURITY_DIR="${COHORT_DDS_SECURITY_DIR}")
endif()
