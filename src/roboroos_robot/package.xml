<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>roboroos_robot</name>
  <version>0.1.0</version>
  <description>On-board robot software: 25 Hz cognitive loop (occupancy grid, flood fill, kicking, path integration) and 1 kHz schema/servo loop (paper section 3).</description>
  <maintainer email="dev@roboroos.invalid">roboroos developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>roboroos_common</exec_depend>
  <exec_depend>roboroos_msgs</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
