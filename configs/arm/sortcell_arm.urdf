<?xml version="1.0"?>
<!-- The default arm of the sortcell cell: a 6-axis modular manipulator of
     rotary modules (yaw, pitch, pitch, roll, pitch, roll) with a spherical-ish
     wrist and a parallel gripper. Robot base frame: x forward, y left, z up;
     base_link sits on the floor plane of the table top (z = 0).
     Shoulder axis at z = 0.40 m, upper arm 0.55 m, forearm 0.50 m to the wrist
     pitch axis, 0.22 m from there to the tool point (flange 0.08 + gripper 0.14):
     1.13 m from shoulder to flange, about 1.03 m horizontal reach with the
     gripper pointing down at table height.
     All joints zero: the arm stands straight up. tool0: z axis = approach
     direction of the gripper, at the middle of its closed fingers.
     Accelerations are not part of URDF: they are in the cell config (arm.acceleration). -->
<robot name="sortcell_arm">
  <material name="module_grey"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="gripper_black"><color rgba="0.1 0.1 0.1 1"/></material>
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.050" rpy="0 0 0"/>
      <geometry><cylinder length="0.100" radius="0.090"/></geometry>
      <material name="module_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.050" rpy="0 0 0"/>
      <geometry><cylinder length="0.100" radius="0.090"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.050" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.01715" ixy="0" ixz="0" iyy="0.01715" iyz="0" izz="0.02430"/>
    </inertial>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.100" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.23" upper="3.23" velocity="1.5" effort="150"/>
  </joint>
  <link name="link_1">
    <visual>
      <origin xyz="0 0 0.150" rpy="0 0 0"/>
      <geometry><cylinder length="0.300" radius="0.080"/></geometry>
      <material name="module_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.150" rpy="0 0 0"/>
      <geometry><cylinder length="0.300" radius="0.080"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.150" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.04550" ixy="0" ixz="0" iyy="0.04550" iyz="0" izz="0.01600"/>
    </inertial>
  </link>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0.300" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="1.2" effort="150"/>
  </joint>
  <link name="link_2">
    <visual>
      <origin xyz="0 0 0.275" rpy="0 0 0"/>
      <geometry><cylinder length="0.550" radius="0.070"/></geometry>
      <material name="module_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.275" rpy="0 0 0"/>
      <geometry><cylinder length="0.550" radius="0.070"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.275" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.10573" ixy="0" ixz="0" iyy="0.10573" iyz="0" izz="0.00980"/>
    </inertial>
  </link>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 0.550" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="2.8" velocity="1.5" effort="80"/>
  </joint>
  <link name="link_3">
    <visual>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><cylinder length="0.250" radius="0.060"/></geometry>
      <material name="module_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><cylinder length="0.250" radius="0.060"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.01527" ixy="0" ixz="0" iyy="0.01527" iyz="0" izz="0.00450"/>
    </inertial>
  </link>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.250" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.23" upper="3.23" velocity="2.0" effort="30"/>
  </joint>
  <link name="link_4">
    <visual>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><cylinder length="0.250" radius="0.055"/></geometry>
      <material name="module_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><cylinder length="0.250" radius="0.055"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.01193" ixy="0" ixz="0" iyy="0.01193" iyz="0" izz="0.00302"/>
    </inertial>
  </link>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0.250" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.1" upper="2.1" velocity="2.0" effort="30"/>
  </joint>
  <link name="link_5">
    <visual>
      <origin xyz="0 0 0.040" rpy="0 0 0"/>
      <geometry><cylinder length="0.080" radius="0.050"/></geometry>
      <material name="module_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.040" rpy="0 0 0"/>
      <geometry><cylinder length="0.080" radius="0.050"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.040" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.00116" ixy="0" ixz="0" iyy="0.00116" iyz="0" izz="0.00125"/>
    </inertial>
  </link>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 0.080" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.23" upper="3.23" velocity="2.5" effort="15"/>
  </joint>
  <link name="link_6">
    <visual>
      <origin xyz="0 0 0.070" rpy="0 0 0"/>
      <geometry><cylinder length="0.140" radius="0.040"/></geometry>
      <material name="module_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.070" rpy="0 0 0"/>
      <geometry><cylinder length="0.140" radius="0.040"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.070" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00122" ixy="0" ixz="0" iyy="0.00122" iyz="0" izz="0.00048"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <!-- Turned half a turn about z, so that a tool pointing down with yaw 0 (tool x along
         the robot's x) has joint_6 = joint_1: yaw = joint_1 - joint_6. -->
    <origin xyz="0 0 0.140" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="tool0"/>
</robot>
