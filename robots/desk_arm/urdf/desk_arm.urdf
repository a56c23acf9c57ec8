<?xml version="1.0"?>
<!-- A small desk arm written for Pendant's URDF support: a yaw/pitch/pitch/roll arm with a two-finger gripper whose
     right finger mimics the left one (a tree with a mimic joint), a base mesh in the ROS package layout
     (desk_arm/urdf/ beside desk_arm/meshes/), a continuous wrist roll and an arbitrary joint axis.
     Tip: the tool0 link (see desk_arm.pendant.yaml). -->
<robot name="desk_arm">
  <material name="blue"><color rgba="0.15 0.45 0.8 1"/></material>
  <material name="grey"><color rgba="0.3 0.3 0.33 1"/></material>
  <material name="orange"><color rgba="0.9 0.55 0.1 1"/></material>

  <link name="base_link">
    <visual><geometry><mesh filename="package://desk_arm/meshes/base.stl"/></geometry><material name="grey"/></visual>
  </link>
  <link name="turret">
    <visual><origin xyz="0 0 0.04"/><geometry><cylinder radius="0.045" length="0.08"/></geometry><material name="blue"/></visual>
  </link>
  <link name="upper_arm">
    <visual><origin xyz="0 0 0.11"/><geometry><box size="0.05 0.05 0.22"/></geometry><material name="blue"/></visual>
  </link>
  <link name="forearm">
    <visual><origin xyz="0.09 0 0"/><geometry><box size="0.18 0.04 0.04"/></geometry><material name="blue"/></visual>
  </link>
  <link name="wrist">
    <visual><origin xyz="0.02 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="0.04"/></geometry><material name="grey"/></visual>
  </link>
  <link name="hand">
    <visual><origin xyz="0.01 0 0"/><geometry><box size="0.02 0.08 0.03"/></geometry><material name="grey"/></visual>
  </link>
  <link name="finger_left">
    <visual><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.01 0.02"/></geometry><material name="orange"/></visual>
  </link>
  <link name="finger_right">
    <visual><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.01 0.02"/></geometry><material name="orange"/></visual>
  </link>
  <link name="tool0"/>

  <joint name="yaw" type="revolute">
    <parent link="base_link"/><child link="turret"/>
    <origin xyz="0 0 0.12"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="10" velocity="2.0"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="turret"/><child link="upper_arm"/>
    <origin xyz="0 0 0.08"/><axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="10" velocity="2.0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0 0 0.22"/><axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="2.2" effort="10" velocity="2.0"/>
  </joint>
  <joint name="wrist_pitch" type="revolute">
    <parent link="forearm"/><child link="wrist"/>
    <origin xyz="0.18 0 0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-1.8" upper="1.8" effort="5" velocity="3.0"/>
  </joint>
  <joint name="wrist_roll" type="continuous">
    <parent link="wrist"/><child link="hand"/>
    <origin xyz="0.04 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="hand"/><child link="finger_left"/>
    <origin xyz="0.02 0.01 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.03" effort="5" velocity="0.05"/>
  </joint>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="hand"/><child link="finger_right"/>
    <origin xyz="0.02 -0.01 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.03" upper="0" effort="5" velocity="0.05"/>
    <mimic joint="finger_left_joint" multiplier="-1" offset="0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="hand"/><child link="tool0"/>
    <origin xyz="0.08 0 0"/>
  </joint>
</robot>
