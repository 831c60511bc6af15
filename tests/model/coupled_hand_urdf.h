#pragma once
// A minimal two-finger URDF hand whose thumb has a coupled joint with narrower limits than its
// actuated joint, for the tests of every module that checks coupled-joint limits (datasets plan
// checks, planner IK).

namespace vsg::testing {

/// Hand "coupled": thumb_j0 (limits [-1, 1]) drives the mimic joint thumb_j1 = 2 · thumb_j0
/// whose own limits are [-0.5, 0.5], which leaves thumb_j0 in [-0.25, 0.25]; index_j0 in
/// [-1, 1]. All joints turn about y; the thumb has two 0.05 m links along z, the index (based at
/// x = 0.1 m) one; the fingertips are spheres of radius 0.01 m.
inline constexpr const char* kCoupledHandUrdf = R"(<?xml version="1.0"?>
<robot name="coupled">
  <link name="palm"><inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <joint name="thumb_j0" type="revolute"><parent link="palm"/><child link="thumb_a"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="thumb_a"><inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial></link>
  <joint name="thumb_j1" type="revolute"><parent link="thumb_a"/><child link="thumb_b"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <mimic joint="thumb_j0" multiplier="2" offset="0"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
  <link name="thumb_b"><inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial></link>
  <joint name="thumb_tip_joint" type="fixed"><parent link="thumb_b"/><child link="thumb_tip"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/></joint>
  <link name="thumb_tip"><collision name="fingertip"><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="index_j0" type="revolute"><parent link="palm"/><child link="index_a"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="index_a"><inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial></link>
  <joint name="index_tip_joint" type="fixed"><parent link="index_a"/><child link="index_tip"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/></joint>
  <link name="index_tip"><collision name="fingertip"><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision></link>
</robot>
)";

}  // namespace vsg::testing
