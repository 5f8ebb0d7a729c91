<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>roboroos_eval</name>
  <version>0.1.0</version>
  <description>The evaluation studies (navigation, kicking, latency) on the real graph: the graph runner, seeded scenarios, metrics, tables and plots.</description>
  <maintainer email="dev@roboroos.invalid">roboroos developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>roboroos_bringup</exec_depend>
  <exec_depend>roboroos_common</exec_depend>
  <exec_depend>roboroos_msgs</exec_depend>
  <exec_depend>roboroos_sim</exec_depend>
  <exec_depend>roboroos_vision</exec_depend>
  <exec_depend>roboroos_maps</exec_depend>
  <exec_depend>roboroos_robot</exec_depend>
  <exec_depend>roboroos_arena</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
