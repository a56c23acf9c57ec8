<?xml version="1.0"?>
<!-- demo_arm.urdf written as vendors write their descriptions: a top file that takes arguments, includes the macro
     file through $(find PKG) and calls the macro (tests/robotfile/test_xacro.py expands it to the same robot). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="pendant_demo_arm">
  <xacro:arg name="prefix" default=""/>
  <xacro:include filename="$(find pendant_demo_description)/urdf/inc/demo_arm_macro.xacro"/>
  <xacro:demo_arm prefix="$(arg prefix)"/>
</robot>
