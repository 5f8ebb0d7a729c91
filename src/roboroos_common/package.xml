<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>roboroos_common</name>
  <version>0.1.0</version>
  <description>Shared field geometry (RoboCup-98 small-size), grid conversions, the robot hardware interface and node plumbing used by every roboroos package.</description>
  <maintainer email="dev@roboroos.invalid">roboroos developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>roboroos_msgs</exec_depend>
  <exec_depend>rclpy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
