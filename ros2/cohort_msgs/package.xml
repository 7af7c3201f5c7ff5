<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>cohort_msgs</name>
  <version>0.1.0</version>
  <description>
    The messages of cohort's distributed runtime (cohort world / agent / launch): agent states,
    sensor views, commands, heartbeats and the world's status, so that ROS 2 nodes can read and
    write the topics under /cohort/.
  </description>
  <maintainer email="cohort@example.org">cohort</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>builtin_interfaces</depend>
  <depend>geometry_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
