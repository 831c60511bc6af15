<?xml version="1.0"?>
<!--
  vsg-gripper3: a small three-finger gripper-like test hand, designed for vsgrasp's tests (not a
  real product; every number below is our design choice, an estimate where it says so). It
  exists to show that a hand the code has never heard of plans, simulates and maps with no code
  change: its thumb is not named "thumb" (the traits sidecar vsg-gripper3.traits.json names the
  finger "anchor" as the thumb), it has three joints per finger where the built-in hands have
  four, and it has no joint torque sensors.
  Units: metres, radians, kilograms.

  Layout (palm frame H): the palm is a box below z = 0; every finger stands on the palm's top
  face along +z. "anchor" stands alone at x = +40 mm facing -x; "left" and "right" stand side
  by side at x = -40 mm, y = +/-25 mm, facing +x: the two fingers close against the anchor like
  a gripper's two jaws against one. Each finger: j0 spread about its long axis (z), 15 mm to
  j1, flexion about y, a 50 mm proximal link to j2, flexion about y, 35 mm to the fingertip
  centre. Contact spheres r = 12 mm. Effort 0.7 N m per joint and velocity 7 rad/s: a geared DC
  motor of the Allegro V4's class (its manual's 0.7 N m maximum), our choice.
  Masses (estimates, a 3D-printed finger with small motors): palm 0.30 kg, per finger
  base 0.010 kg, proximal 0.045 kg, distal 0.025 kg, tip 0.008 kg; inertias of uniform boxes of
  the link's collision box (20 x 20 mm cross-section), the tip a uniform sphere.
-->
<robot name="vsg-gripper3">
  <link name="palm">
    <inertial>
      <!-- 0.30 kg, a uniform box 100 x 90 x 30 mm (estimate) -->
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.0002725" iyz="0" izz="0.0004525"/>
    </inertial>
    <collision name="palm">
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.1 0.09 0.03"/></geometry>
    </collision>
  </link>

  <!-- ===================== anchor (closes toward -x of H) ===================== -->
  <joint name="anchor_j0" type="revolute">
    <!-- spread about the finger's long axis -->
    <parent link="palm"/>
    <child link="anchor_link0"/>
    <origin xyz="0.04 0.0 0.0" rpy="0 0 3.14159265"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="0.7" velocity="7"/>
  </joint>
  <link name="anchor_link0">
    <inertial>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="5.208333333e-07" ixy="0" ixz="0" iyy="5.208333333e-07" iyz="0" izz="6.666666667e-07"/>
    </inertial>
    <collision name="link0">
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.015"/></geometry>
    </collision>
  </link>
  <joint name="anchor_j1" type="revolute">
    <!-- proximal flexion; negative opens the finger away from the others -->
    <parent link="anchor_link0"/>
    <child link="anchor_link1"/>
    <origin xyz="0 0 0.015" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="1.6" effort="0.7" velocity="7"/>
  </joint>
  <link name="anchor_link1">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="1.0875e-05" ixy="0" ixz="0" iyy="1.0875e-05" iyz="0" izz="3e-06"/>
    </inertial>
    <collision name="link1">
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.05"/></geometry>
    </collision>
  </link>
  <joint name="anchor_j2" type="revolute">
    <!-- distal flexion -->
    <parent link="anchor_link1"/>
    <child link="anchor_link2"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.7" effort="0.7" velocity="7"/>
  </joint>
  <link name="anchor_link2">
    <inertial>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="3.385416667e-06" ixy="0" ixz="0" iyy="3.385416667e-06" iyz="0" izz="1.666666667e-06"/>
    </inertial>
    <collision name="link2">
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.035"/></geometry>
    </collision>
  </link>
  <joint name="anchor_tip_joint" type="fixed">
    <parent link="anchor_link2"/>
    <child link="anchor_tip"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
  </joint>
  <link name="anchor_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="4.608e-07" ixy="0" ixz="0" iyy="4.608e-07" iyz="0" izz="4.608e-07"/>
    </inertial>
    <collision name="fingertip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

  <!-- ===================== left (closes toward +x of H) ===================== -->
  <joint name="left_j0" type="revolute">
    <!-- spread about the finger's long axis -->
    <parent link="palm"/>
    <child link="left_link0"/>
    <origin xyz="-0.04 0.025 0.0" rpy="0 0 0.00000000"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="0.7" velocity="7"/>
  </joint>
  <link name="left_link0">
    <inertial>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="5.208333333e-07" ixy="0" ixz="0" iyy="5.208333333e-07" iyz="0" izz="6.666666667e-07"/>
    </inertial>
    <collision name="link0">
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.015"/></geometry>
    </collision>
  </link>
  <joint name="left_j1" type="revolute">
    <!-- proximal flexion; negative opens the finger away from the others -->
    <parent link="left_link0"/>
    <child link="left_link1"/>
    <origin xyz="0 0 0.015" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="1.6" effort="0.7" velocity="7"/>
  </joint>
  <link name="left_link1">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="1.0875e-05" ixy="0" ixz="0" iyy="1.0875e-05" iyz="0" izz="3e-06"/>
    </inertial>
    <collision name="link1">
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.05"/></geometry>
    </collision>
  </link>
  <joint name="left_j2" type="revolute">
    <!-- distal flexion -->
    <parent link="left_link1"/>
    <child link="left_link2"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.7" effort="0.7" velocity="7"/>
  </joint>
  <link name="left_link2">
    <inertial>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="3.385416667e-06" ixy="0" ixz="0" iyy="3.385416667e-06" iyz="0" izz="1.666666667e-06"/>
    </inertial>
    <collision name="link2">
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.035"/></geometry>
    </collision>
  </link>
  <joint name="left_tip_joint" type="fixed">
    <parent link="left_link2"/>
    <child link="left_tip"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
  </joint>
  <link name="left_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="4.608e-07" ixy="0" ixz="0" iyy="4.608e-07" iyz="0" izz="4.608e-07"/>
    </inertial>
    <collision name="fingertip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

  <!-- ===================== right (closes toward +x of H) ===================== -->
  <joint name="right_j0" type="revolute">
    <!-- spread about the finger's long axis -->
    <parent link="palm"/>
    <child link="right_link0"/>
    <origin xyz="-0.04 -0.025 0.0" rpy="0 0 0.00000000"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="0.7" velocity="7"/>
  </joint>
  <link name="right_link0">
    <inertial>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="5.208333333e-07" ixy="0" ixz="0" iyy="5.208333333e-07" iyz="0" izz="6.666666667e-07"/>
    </inertial>
    <collision name="link0">
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.015"/></geometry>
    </collision>
  </link>
  <joint name="right_j1" type="revolute">
    <!-- proximal flexion; negative opens the finger away from the others -->
    <parent link="right_link0"/>
    <child link="right_link1"/>
    <origin xyz="0 0 0.015" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="1.6" effort="0.7" velocity="7"/>
  </joint>
  <link name="right_link1">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="1.0875e-05" ixy="0" ixz="0" iyy="1.0875e-05" iyz="0" izz="3e-06"/>
    </inertial>
    <collision name="link1">
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.05"/></geometry>
    </collision>
  </link>
  <joint name="right_j2" type="revolute">
    <!-- distal flexion -->
    <parent link="right_link1"/>
    <child link="right_link2"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.7" effort="0.7" velocity="7"/>
  </joint>
  <link name="right_link2">
    <inertial>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="3.385416667e-06" ixy="0" ixz="0" iyy="3.385416667e-06" iyz="0" izz="1.666666667e-06"/>
    </inertial>
    <collision name="link2">
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.035"/></geometry>
    </collision>
  </link>
  <joint name="right_tip_joint" type="fixed">
    <parent link="right_link2"/>
    <child link="right_tip"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
  </joint>
  <link name="right_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="4.608e-07" ixy="0" ixz="0" iyy="4.608e-07" iyz="0" izz="4.608e-07"/>
    </inertial>
    <collision name="fingertip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
</robot>
