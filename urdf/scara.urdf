<?xml version="1.0"?>
<!--
  SCARA of the paper (Section V): m1 = 11.94 kg, a1 = 0.33 m, m2 = 37.973 kg,
  a2 = 0.27 m, m3 = 0.263 kg.
  - joint1: revolute about the vertical z axis at the top of the base column.
  - joint2: revolute about z at the end of link 1 (x = a1).
  - joint3: prismatic along the vertical at the end of link 2 (x = a2),
    axis (0 0 -1): positive q3 moves the quill DOWN, so gravity pulls q3 positive.
  Links 1 and 2 are uniform slender rods along x: COM at mid-length, inertia
  about the COM's vertical axis izz = m a^2 / 12 (and iyy = izz, as for any rod
  along x); ixx is the small spin inertia of a 2 cm radius rod, m r^2 / 2.
  Link 3 is point-like (1e-6 kg m^2).
  Only izz of links 1-2 and the masses enter the dynamics of this arm (all joint
  axes are parallel to z), see tests/test_robot.py for the analytic model.
  Visual geometry only: it has no mass and does not enter the dynamics. The quill's
  visual is as long as the stroke of joint3, so it stays attached to link 2.
-->
<robot name="scara">
  <material name="base_grey"><color rgba="0.35 0.37 0.40 1.0"/></material>
  <material name="link_orange"><color rgba="0.95 0.55 0.15 1.0"/></material>
  <material name="link_blue"><color rgba="0.20 0.45 0.80 1.0"/></material>
  <material name="quill_steel"><color rgba="0.80 0.80 0.82 1.0"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.40 0.40 0.05"/></geometry>
      <material name="base_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.80" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="1.50"/></geometry>
      <material name="base_grey"/>
    </visual>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 1.60" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="500" velocity="3.0"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="0.165 0 0" rpy="0 0 0"/>
      <mass value="11.94"/>
      <inertia ixx="0.002388" ixy="0" ixz="0" iyy="0.108355" iyz="0" izz="0.108355"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.10"/></geometry>
      <material name="link_orange"/>
    </visual>
    <visual>
      <origin xyz="0.165 0 0" rpy="0 0 0"/>
      <geometry><box size="0.33 0.10 0.08"/></geometry>
      <material name="link_orange"/>
    </visual>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.33 0 -0.09" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="500" velocity="3.0"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0.135 0 0" rpy="0 0 0"/>
      <mass value="37.973"/>
      <inertia ixx="0.007595" ixy="0" ixz="0" iyy="0.230686" iyz="0" izz="0.230686"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.09"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0.135 0 0" rpy="0 0 0"/>
      <geometry><box size="0.27 0.09 0.07"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0.27 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.10"/></geometry>
      <material name="link_blue"/>
    </visual>
  </link>

  <joint name="joint3" type="prismatic">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.27 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.20" upper="1.40" effort="500" velocity="2.0"/>
  </joint>

  <link name="link3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.263"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
    <!-- the quill: a rod from the tool (z = -0.17) up to z = 1.47, so that it runs
         through link 2's end hub over the whole stroke of joint3 (-0.20 m to 1.40 m) -->
    <visual>
      <origin xyz="0 0 0.65" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="1.64"/></geometry>
      <material name="quill_steel"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="quill_steel"/>
    </visual>
  </link>

  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool0"/>
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
