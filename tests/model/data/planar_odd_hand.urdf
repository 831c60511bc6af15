<?xml version="1.0"?>
<!--
  A valid but unusual two-finger hand with closed-form kinematics, for the hand and kinematics
  tests. Everything lies in the palm's x-y plane.
  - The index finger comes first in the document; the thumb must still be listed first.
  - index: a prismatic joint along x (q), a continuous joint about z (q'), and a revolute joint
    coupled to the continuous one by <mimic multiplier="2" offset="0.1">:
      tip = (q + 0.01 + 0.04 cos q' + 0.02 cos(3 q' + 0.1), -0.03 + 0.04 sin q' + 0.02 sin(3 q' + 0.1), 0)
  - thumb: two revolute joints about z, links 50 and 30 mm:
      tip = (0.05 cos a + 0.03 cos(a + b), 0.03 + 0.05 sin a + 0.03 sin(a + b), 0)
    with a second, non-fingertip collision on the tip link and the sphere off the tip origin.
  Link masses are arbitrary test values.
-->
<robot name="planar_odd_hand">
  <link name="palm">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
  </link>

  <joint name="index_slide" type="prismatic">
    <parent link="palm"/>
    <child link="index_carriage"/>
    <origin xyz="0 -0.03 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.02" effort="5" velocity="0.1"/>
  </joint>
  <link name="index_carriage">
    <inertial>
      <origin xyz="0.002 0.001 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="2e-6" ixy="0" ixz="0" iyy="3e-6" iyz="0" izz="4e-6"/>
    </inertial>
  </link>
  <joint name="index_turn" type="continuous">
    <parent link="index_carriage"/>
    <child link="index_link1"/>
    <origin xyz="0.01 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="0.5" velocity="3"/>
  </joint>
  <link name="index_link1">
    <inertial>
      <origin xyz="0.02 0.002 0.001" rpy="0.3 0.2 0.1"/>
      <mass value="0.02"/>
      <inertia ixx="1e-6" ixy="1e-7" ixz="0" iyy="5e-6" iyz="0" izz="5.5e-6"/>
    </inertial>
  </link>
  <joint name="index_coupled" type="revolute">
    <parent link="index_link1"/>
    <child link="index_link2"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <mimic joint="index_turn" multiplier="2" offset="0.1"/>
    <limit lower="-3" upper="3" effort="0.3" velocity="3"/>
  </joint>
  <link name="index_link2">
    <inertial>
      <origin xyz="0.01 -0.001 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="5e-7" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1.2e-6"/>
    </inertial>
  </link>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_link2"/>
    <child link="index_tip"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
  </joint>
  <link name="index_tip">
    <collision name="fingertip">
      <geometry><sphere radius="0.006"/></geometry>
    </collision>
  </link>

  <joint name="thumb_a" type="revolute">
    <parent link="palm"/>
    <child link="thumb_link1"/>
    <origin xyz="0 0.03 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="2"/>
  </joint>
  <link name="thumb_link1">
    <inertial>
      <origin xyz="0.025 0.003 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="9e-6" iyz="0" izz="9.5e-6"/>
    </inertial>
  </link>
  <joint name="thumb_b" type="revolute">
    <parent link="thumb_link1"/>
    <child link="thumb_link2"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="0.8" velocity="2"/>
  </joint>
  <link name="thumb_link2">
    <inertial>
      <origin xyz="0.015 0 0.002" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="6e-7" ixy="0" ixz="0" iyy="3e-6" iyz="0" izz="3.2e-6"/>
    </inertial>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_link2"/>
    <child link="thumb_tip"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
  </joint>
  <link name="thumb_tip">
    <collision name="pad">
      <origin xyz="-0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.01"/></geometry>
    </collision>
    <collision name="fingertip">
      <origin xyz="-0.005 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </collision>
  </link>
</robot>
