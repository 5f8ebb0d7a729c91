cmake_minimum_required(VERSION 3.16)
project(roboroos_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/RobotObservation.msg"
  "msg/BallObservation.msg"
  "msg/TrackEvent.msg"
  "msg/VisionFrame.msg"
  "msg/PlannerCommand.msg"
  "msg/CommandList.msg"
  "msg/RfPacket.msg"
  "msg/RefereeState.msg"
  "msg/RobotStatus.msg"
  "msg/WheelCommand.msg"
  "msg/EncoderState.msg"
  "srv/PlaceObjects.srv"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs
)

# The PyPI wheels' exported *__rosidl_generator_py targets carry the include directories of the
# machine that built them (/opt/python/...). Repoint them at this build's Python and numpy, or
# CMake's generate step rejects the non-existent paths (see docs/architecture.md, "Building").
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
get_property(_imported_targets DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach(_target IN LISTS _imported_targets)
  get_target_property(_includes ${_target} INTERFACE_INCLUDE_DIRECTORIES)
  if(_includes AND "${_includes}" MATCHES "/opt/python/")
    set_target_properties(${_target} PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${Python3_INCLUDE_DIRS};${Python3_NumPy_INCLUDE_DIRS}")
  endif()
endforeach()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
