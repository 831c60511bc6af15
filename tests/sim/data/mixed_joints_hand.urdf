<?xml version="1.0"?>
<!-- vsgrasp sim test hand: every joint type the plant supports, tilted axes, a mimic joint with
     multiplier 0.5 and offset 0.1, a massless link, fixed joints inside a chain. -->
<robot name="mixed_joints_test_hand">
  <link name="palm">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.5"/><inertia ixx="4e-4" ixy="0" ixz="0" iyy="4e-4" iyz="0" izz="4e-4"/></inertial>
    <collision name="pusher"><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <link name="thumb_l1">
    <inertial><origin xyz="0.02 0.001 0"/><mass value="0.03"/><inertia ixx="2e-6" ixy="1e-7" ixz="0" iyy="5e-6" iyz="0" izz="5e-6"/></inertial>
    <collision name="l1"><origin xyz="0.02 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.006" length="0.03"/></geometry></collision>
  </link>
  <joint name="thumb_j1" type="revolute"><parent link="palm"/><child link="thumb_l1"/>
    <origin xyz="0.03 0.02 0.05" rpy="0.3 -0.2 0.7"/><axis xyz="0.2 0.3 0.93"/>
    <limit lower="-1.0" upper="1.2" effort="1.0" velocity="3"/></joint>
  <link name="thumb_l2">
    <inertial><origin xyz="0.015 0 0.002"/><mass value="0.02"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="3e-6" iyz="0" izz="3e-6"/></inertial>
  </link>
  <joint name="thumb_j2" type="continuous"><parent link="thumb_l1"/><child link="thumb_l2"/>
    <origin xyz="0.04 0 0" rpy="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit effort="0.5" velocity="3"/></joint>
  <link name="thumb_tip">
    <collision name="fingertip"><origin xyz="0.01 0.002 -0.001"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed"><parent link="thumb_l2"/><child link="thumb_tip"/>
    <origin xyz="0.03 0 0" rpy="0.1 0.2 0.3"/></joint>
  <link name="index_slide"/>
  <joint name="index_slider" type="prismatic"><parent link="palm"/><child link="index_slide"/>
    <origin xyz="-0.03 -0.02 0.05" rpy="0 0 0"/><axis xyz="0.6 0 0.8"/>
    <limit lower="-0.02" upper="0.03" effort="20" velocity="0.1"/></joint>
  <link name="index_mount"/>
  <joint name="index_mount_joint" type="fixed"><parent link="index_slide"/><child link="index_mount"/>
    <origin xyz="0 0 0.01" rpy="0 0.4 0"/></joint>
  <link name="index_l1">
    <inertial><origin xyz="0.02 0 0"/><mass value="0.03"/><inertia ixx="2e-6" ixy="0" ixz="0" iyy="5e-6" iyz="0" izz="5e-6"/></inertial>
  </link>
  <joint name="index_j1" type="revolute"><parent link="index_mount"/><child link="index_l1"/>
    <origin xyz="0 0 0" rpy="1.5707963 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="1.5" effort="1.0" velocity="3"/></joint>
  <link name="index_l2">
    <inertial><origin xyz="0.012 0 0"/><mass value="0.015"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="2e-6"/></inertial>
    <collision name="l2"><origin xyz="0.012 0 0"/><geometry><box size="0.02 0.012 0.01"/></geometry></collision>
  </link>
  <joint name="index_j2" type="revolute"><parent link="index_l1"/><child link="index_l2"/>
    <origin xyz="0.04 0 0" rpy="0 0 -0.3"/><axis xyz="0 0 -1"/>
    <limit lower="-0.4" upper="1.0" effort="0.5" velocity="3"/>
    <mimic joint="index_j1" multiplier="0.5" offset="0.1"/></joint>
  <link name="index_tip">
    <collision name="fingertip"><origin xyz="0.008 0 0"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>
  <joint name="index_tip_joint" type="fixed"><parent link="index_l2"/><child link="index_tip"/>
    <origin xyz="0.025 0 0" rpy="0 0 0"/></joint>
</robot>
