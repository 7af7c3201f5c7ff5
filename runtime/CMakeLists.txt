# The distributed runtime: one process per robot over Eclipse Cyclone DDS (docs/distributed.md).
# Built only when CycloneDDS is found; a thin layer over the cohort library.

enable_language(C)

# The message types, compiled from IDL by idlc into C types and topic descriptors (final
# extensibility: plain XCDR1, what rmw_cyclonedds_cpp reads and writes for ROS 2 messages).
set(COHORT_IDL_DIR ${PROJECT_SOURCE_DIR}/dds/idl)
idlc_generate(TARGET cohort_msgs_idl
              FILES ${COHORT_IDL_DIR}/builtin_interfaces.idl ${COHORT_IDL_DIR}/std_msgs.idl
                    ${COHORT_IDL_DIR}/geometry_msgs.idl ${COHORT_IDL_DIR}/cohort_msgs.idl
              INCLUDES ${COHORT_IDL_DIR}
              DEFAULT_EXTENSIBILITY final)
# Generated C: compiled on its own, without the project's warnings-as-errors.
add_library(cohort_msgs STATIC)
target_link_libraries(cohort_msgs PUBLIC cohort_msgs_idl CycloneDDS::ddsc)
set_target_properties(cohort_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE C)

file(GLOB COHORT_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cohort_dds STATIC ${COHORT_DDS_SOURCES})
add_library(cohort::dds ALIAS cohort_dds)
target_include_directories(cohort_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cohort_dds PUBLIC cohort::cohort PRIVATE cohort_msgs cohort_options)
