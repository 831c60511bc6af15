<?xml version="1.0"?>
<!-- vsgrasp sim test rig for the friction pairs (tests/sim/friction_pair_test.cc): a palm that is
     a flat 200 x 200 x 20 mm box (its top face a bed of 10 mm spheres for an object to lie on)
     and two one-joint fingers hanging straight down from its underside, each with a fingertip
     sphere (r 8 mm) 60 mm below its joint axis (the y axis of the palm), so a lowered palm puts
     both fingertips on the table, straight under their axes. -->
<robot name="friction_rig_hand">
  <link name="palm">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="2e-3" ixy="0" ixz="0" iyy="2e-3" iyz="0" izz="3e-3"/></inertial>
    <collision name="bed"><origin xyz="0 0 0"/><geometry><box size="0.2 0.2 0.02"/></geometry></collision>
  </link>
  <link name="thumb_l1">
    <inertial><origin xyz="0 0 -0.03"/><mass value="0.02"/><inertia ixx="6e-6" ixy="0" ixz="0" iyy="6e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <joint name="thumb_j1" type="revolute"><parent link="palm"/><child link="thumb_l1"/>
    <origin xyz="0.07 0 -0.03" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="2.0" velocity="3"/></joint>
  <link name="thumb_tip">
    <collision name="fingertip"><origin xyz="0 0 0"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed"><parent link="thumb_l1"/><child link="thumb_tip"/>
    <origin xyz="0 0 -0.06" rpy="0 0 0"/></joint>
  <link name="index_l1">
    <inertial><origin xyz="0 0 -0.03"/><mass value="0.02"/><inertia ixx="6e-6" ixy="0" ixz="0" iyy="6e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <joint name="index_j1" type="revolute"><parent link="palm"/><child link="index_l1"/>
    <origin xyz="-0.07 0 -0.03" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="2.0" velocity="3"/></joint>
  <link name="index_tip">
    <collision name="fingertip"><origin xyz="0 0 0"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>
  <joint name="index_tip_joint" type="fixed"><parent link="index_l1"/><child link="index_tip"/>
    <origin xyz="0 0 -0.06" rpy="0 0 0"/></joint>
</robot>
