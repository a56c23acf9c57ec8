<?xml version="1.0"?>
<!-- The macro half of demo_arm.urdf.xacro (as vendors split theirs: ur_macro.xacro, m10ia_macro.xacro): it defines
     the arm and draws nothing by itself, so the picker does not list it. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="pkg" value="package://pendant_demo_description/meshes"/>
  <xacro:property name="upper_arm" value="0.3"/>
  <xacro:property name="forearm" value="0.26"/>

  <xacro:macro name="mesh_link" params="name visual collision:=''">
    <link name="${name}">
      <visual><geometry><mesh filename="${pkg}/visual/${visual}"/></geometry></visual>
      <xacro:if value="${collision != ''}">
        <collision><geometry><mesh filename="${pkg}/collision/${collision}"/></geometry></collision>
      </xacro:if>
    </link>
  </xacro:macro>

  <xacro:macro name="turn" params="name parent child z axis lower upper effort">
    <joint name="${name}" type="revolute">
      <parent link="${parent}"/><child link="${child}"/>
      <origin xyz="0 0 ${z}"/><axis xyz="${axis}"/>
      <limit lower="${lower}" upper="${upper}" effort="${effort}" velocity="2"/>
    </joint>
  </xacro:macro>

  <xacro:macro name="demo_arm" params="prefix">
    <material name="blue"><color rgba="0.16 0.42 0.75 1"/></material>
    <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
    <link name="${prefix}base_link">
      <visual><geometry><mesh filename="${pkg}/visual/base.dae"/></geometry></visual>
      <collision><geometry><mesh filename="${pkg}/collision/base.stl"/></geometry></collision>
      <inertial><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    </link>
    <link name="${prefix}shoulder_link">
      <visual><geometry><mesh filename="${pkg}/visual/shoulder.dae"/></geometry></visual>
      <collision><origin xyz="0 0 0.045"/><geometry><cylinder radius="0.055" length="0.09"/></geometry></collision>
    </link>
    <xacro:mesh_link name="${prefix}upper_arm_link" visual="upper_arm.dae" collision="upper_arm.stl"/>
    <link name="${prefix}forearm_link">
      <visual><geometry><mesh filename="${pkg}/visual/forearm.obj"/></geometry></visual>
      <collision><geometry><mesh filename="../meshes/collision/forearm.stl"/></geometry></collision>
    </link>
    <link name="${prefix}wrist_link">
      <visual><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.03" length="0.06"/></geometry><material name="blue"/></visual>
    </link>
    <link name="${prefix}gripper_link">
      <visual><origin xyz="0 0 0.015"/><geometry><mesh filename="package://pendant_demo_gripper/meshes/gripper.stl"/></geometry><material name="orange"/></visual>
    </link>
    <link name="${prefix}probe_link">
      <visual><geometry><mesh filename="package://pendant_demo_tools/meshes/probe.ply"/></geometry></visual>
    </link>
    <link name="${prefix}tool0"/>

    <xacro:turn name="${prefix}shoulder_pan" parent="${prefix}base_link" child="${prefix}shoulder_link" z="0.1"
                axis="0 0 1" lower="-3.14159" upper="3.14159" effort="50"/>
    <joint name="${prefix}shoulder_lift" type="revolute">
      <parent link="${prefix}shoulder_link"/><child link="${prefix}upper_arm_link"/>
      <origin xyz="0 0 0.07"/><axis xyz="0 1 0"/>
      <limit lower="-2" upper="2" effort="50" velocity="2"/>
      <dynamics damping="0.1"/>
    </joint>
    <xacro:turn name="${prefix}elbow" parent="${prefix}upper_arm_link" child="${prefix}forearm_link" z="${upper_arm}"
                axis="0 1 0" lower="${-2.5}" upper="${2.5}" effort="30"/>
    <joint name="${prefix}wrist" type="continuous">
      <parent link="${prefix}forearm_link"/><child link="${prefix}wrist_link"/>
      <origin xyz="0 0 ${forearm}" rpy="0 0 0"/><axis xyz="0 0 1"/>
    </joint>
    <joint name="${prefix}gripper_mount" type="fixed">
      <parent link="${prefix}wrist_link"/><child link="${prefix}gripper_link"/><origin xyz="0 0 ${2 * 0.03}"/>
    </joint>
    <joint name="${prefix}probe_mount" type="fixed">
      <parent link="${prefix}gripper_link"/><child link="${prefix}probe_link"/><origin xyz="0 0 0.03"/>
    </joint>
    <joint name="${prefix}tool0_joint" type="fixed">
      <parent link="${prefix}probe_link"/><child link="${prefix}tool0"/><origin xyz="0 0 0.08"/>
    </joint>
  </xacro:macro>
</robot>
