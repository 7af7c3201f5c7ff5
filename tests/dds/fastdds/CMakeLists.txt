# A Fast DDS program standing in for a ROS 2 node (tests/dds/fastdds_test.sh): Fast DDS is ROS 2's
# default middleware, and its types are generated here by fastddsgen -typeros2 from IDL in the
# shape rosidl gives ROS 2's interfaces: ROS 2's own types from idl/ (written for these tests),
# cohort_msgs from the package's .msg files (ros2/cohort_msgs/msg) through ros2/msg_idl.py, as
# rosidl would. Nothing here is shared with the runtime's Cyclone types.
find_program(COHORT_FASTDDSGEN fastddsgen)
find_package(Python3 COMPONENTS Interpreter)
if(NOT COHORT_FASTDDSGEN OR NOT Python3_Interpreter_FOUND)
  message(STATUS "fastddsgen or Python 3 not found: no Fast DDS interoperability test")
  return()
endif()

# With TypeObject code (fastddsgen -typeobject) the peer's --type-information announces XTypes
# type information, as a ROS 2 node's types may: to see whether Cyclone DDS still matches.
option(COHORT_FASTDDS_TYPEOBJECT "Generate the Fast DDS test's types with TypeObject code" OFF)
set(typeobject_flag "")
if(COHORT_FASTDDS_TYPEOBJECT)
  set(typeobject_flag -typeobject)
endif()

set(idl_root ${CMAKE_CURRENT_SOURCE_DIR}/idl)
set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(msg_idl_root ${CMAKE_CURRENT_BINARY_DIR}/msg_idl)

# cohort_msgs: .msg -> rosidl-shaped IDL.
file(GLOB cohort_msg_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/ros2/cohort_msgs/msg/*.msg)
set(cohort_idl_files "")
foreach(msg IN LISTS cohort_msg_files)
  get_filename_component(name ${msg} NAME_WE)
  list(APPEND cohort_idl_files ${msg_idl_root}/cohort_msgs/msg/${name}.idl)
endforeach()
add_custom_command(
  OUTPUT ${cohort_idl_files}
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/ros2/msg_idl.py generate ${msg_idl_root}
          cohort_msgs ${cohort_msg_files}
  DEPENDS ${cohort_msg_files} ${PROJECT_SOURCE_DIR}/ros2/msg_idl.py
  COMMENT "cohort_msgs: .msg to IDL")

# Every package's IDL -> C++ types (fastddsgen, one run per package: it is a JVM start each).
file(GLOB_RECURSE ros_idl_files CONFIGURE_DEPENDS RELATIVE ${idl_root} ${idl_root}/*.idl)
set(packages "")
foreach(rel IN LISTS ros_idl_files)
  string(REGEX REPLACE "/.*" "" pkg ${rel})
  list(APPEND packages ${pkg})
  list(APPEND pkg_${pkg}_idl ${idl_root}/${rel})
endforeach()
list(REMOVE_DUPLICATES packages)
set(pkg_cohort_msgs_idl ${cohort_idl_files})
list(APPEND packages cohort_msgs)
# One fastddsgen run per IDL file, in a scratch folder of its own, keeping only that file's own
# outputs. A run also writes the types of every file its IDL includes, and a run over several
# files writes an included file's header more than once: which copy ends up on disk varies, and
# once was a stub without the type. Same-package includes are relative ("Vector3.h") and
# cross-package ones qualified ("std_msgs/msg/Header.h"), so every header is found in gen/ all
# the same. Each run also preprocesses into a temporary folder of its own (-t): by default every
# run writes /tmp/<name>.idl.cc for its file and each file it includes, so two runs at once (of
# one build, or of two builds on one machine) overwrote each other's input.
set(generated_sources "")
set(generated_headers "")
foreach(pkg IN LISTS packages)
  foreach(idl IN LISTS pkg_${pkg}_idl)
    get_filename_component(name ${idl} NAME_WE)
    set(scratch ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen/${pkg}/${name})
    set(kept ${name}.h ${name}.cxx ${name}PubSubTypes.h ${name}PubSubTypes.cxx)
    if(COHORT_FASTDDS_TYPEOBJECT)
      list(APPEND kept ${name}TypeObject.h ${name}TypeObject.cxx)
    endif()
    set(outputs "")
    set(copies "")
    foreach(file IN LISTS kept)
      list(APPEND outputs ${gen_root}/${pkg}/msg/${file})
      list(APPEND copies ${scratch}/${file})
    endforeach()
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${scratch}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${scratch}/tmp ${gen_root}/${pkg}/msg
      COMMAND ${COHORT_FASTDDSGEN} -typeros2 -cs ${typeobject_flag} -replace -t ${scratch}/tmp
              -I ${idl_root} -I ${msg_idl_root} -d ${scratch} ${idl} > ${scratch}.log
      COMMAND ${CMAKE_COMMAND} -E copy ${copies} ${gen_root}/${pkg}/msg/
      DEPENDS ${idl}
      COMMENT "fastddsgen: ${pkg}/msg/${name}")
    foreach(file IN LISTS outputs)
      if(file MATCHES "\\.cxx$")
        list(APPEND generated_sources ${file})
      else()
        list(APPEND generated_headers ${file})
      endif()
    endforeach()
  endforeach()
endforeach()
# Every type generated before any is compiled: a header includes those of other files.
add_custom_target(cohort_fastdds_generate DEPENDS ${generated_sources} ${generated_headers})

# Generated code: built without the project's warnings-as-errors.
add_library(cohort_fastdds_types STATIC ${generated_sources})
target_include_directories(cohort_fastdds_types PUBLIC ${gen_root})
target_link_libraries(cohort_fastdds_types PUBLIC fastrtps fastcdr)
add_dependencies(cohort_fastdds_types cohort_fastdds_generate)

add_executable(cohort_fastdds_peer ${CMAKE_CURRENT_SOURCE_DIR}/peer.cpp)
target_link_libraries(cohort_fastdds_peer PRIVATE cohort_fastdds_types cohort_options)
set_target_properties(cohort_fastdds_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                     ${CMAKE_BINARY_DIR}/bin)
