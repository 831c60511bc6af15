<?xml version="1.0"?>
<!--
  Wonik Allegro Hand V4, right hand. Written for vsgrasp from the numbers in
  shared/reference/hands.md; every number says where it comes from:
    [MAN]  Allegro Hand User's Manual v4.0 / V4 User's Manual 1.1 (Wonik)
    [URDF] the public v4 URDF/xacro of the vendor's ROS packages and the MuJoCo model collection
    estimate   chosen here, with the reasoning next to it.
  Units: metres, radians, kilograms.

  Fingers: thumb, index, middle, ring (vsgrasp lists the thumb first, and so does this file);
  4 joints each, all actuated, 16 coordinates [MAN]. Joint names <finger>_j0..j3; each joint's comment gives its
  Allegro CAN bus joint number (index 0-3, middle 4-7, ring 8-11, thumb 12-15) [MAN].
  Joint origins, axes and limits: the public v4 URDF joint table [URDF]. Effort 0.7 N m per
  joint, the manual's maximum (0.9 N m is overdrive only) [MAN]. Velocity 7 rad/s [URDF].

  Masses: the public URDF link masses [URDF] (they sum to 0.9549 kg) scaled by
  1.20 / 0.9549 = 1.256676 to the manual's total of 1.20 kg [MAN]. The public
  file puts every centre of mass at the link origin; its inertias are not used here. Instead
  each link is treated as a uniform box (the public collision boxes, 19.6 x 27.5 mm in
  cross-section along the link [URDF]): centre of mass at the box centre and box inertia, an
  estimate. The fingertip links keep the public tip mass, as a uniform sphere of the contact
  sphere's radius (estimate).

  Collision: palm box 40.8 x 113 x 95 mm at (-9.3, 0, -47.5) mm [URDF], the link boxes [URDF],
  and the contact spheres <collision name="fingertip"> of radius 14 mm (the v4 tip is 28 mm wide
  [MAN]; the public models use 12 mm) centred at the fingertip frames [URDF].
-->
<robot name="allegro-v4">
  <link name="palm">
    <inertial>
      <!-- mass 0.4154 kg [URDF] x 1.256676; uniform palm box (estimate) -->
      <origin xyz="-0.0093 0 -0.0475" rpy="0 0 0"/>
      <mass value="0.5220232485076971"/>
      <inertia ixx="0.0009480812231647292" ixy="0" ixz="0" iyy="0.0004650200498481516" iyz="0" izz="0.0006278913033825531"/>
    </inertial>
    <collision name="palm">
      <!-- palm box 40.8 x 113 x 95 mm at (-9.3, 0, -47.5) mm [URDF] -->
      <origin xyz="-0.0093 0 -0.0475" rpy="0 0 0"/>
      <geometry><box size="0.0408 0.113 0.095"/></geometry>
    </collision>
  </link>

  <!-- ===================== thumb ===================== -->
  <joint name="thumb_j0" type="revolute">
    <!-- Allegro bus joint 12 [MAN]; thumb base; thumb rotation about -x [URDF] -->
    <parent link="palm"/>
    <child link="thumb_link0"/>
    <origin xyz="-0.0182 0.019333 -0.045987" rpy="0 -1.65806279 -1.57079633"/>
    <axis xyz="-1 0 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="0.263" upper="1.396" effort="0.7" velocity="7"/>
  </joint>
  <link name="thumb_link0">
    <inertial>
      <!-- mass 0.0176 kg [URDF] x 1.256676; CoM and inertia of a uniform box 35.8 x 34 x 45.5 mm, the public link-12 collision box [URDF] (estimate) -->
      <origin xyz="-0.0179 0.009 0.0145" rpy="0 0 0"/>
      <mass value="0.022117499214577445"/>
      <inertia ixx="5.946381820085873e-06" ixy="0" ixz="0" iyy="6.177952036862499e-06" iyz="0" izz="4.4928750654518805e-06"/>
    </inertial>
    <collision name="link0">
      <!-- box 35.8 x 34 x 45.5 mm, the public link-12 collision box [URDF] -->
      <origin xyz="-0.0179 0.009 0.0145" rpy="0 0 0"/>
      <geometry><box size="0.0358 0.034 0.0455"/></geometry>
    </collision>
  </link>
  <joint name="thumb_j1" type="revolute">
    <!-- Allegro bus joint 13 [MAN]; j12 -> j13 offset [URDF] -->
    <parent link="thumb_link0"/>
    <child link="thumb_link1"/>
    <origin xyz="-0.027 0.005 0.0399" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.105" upper="1.163" effort="0.7" velocity="7"/>
  </joint>
  <link name="thumb_link1">
    <inertial>
      <!-- mass 0.0119 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 17.7 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.00885" rpy="0 0 0"/>
      <mass value="0.014954445491674523"/>
      <inertia ixx="1.3328648025971305e-06" ixy="0" ixz="0" iyy="8.69164834014033e-07" iyz="0" izz="1.4211832652633783e-06"/>
    </inertial>
    <collision name="link1">
      <!-- box 19.6 x 27.5 x 17.7 mm along the link [URDF] -->
      <origin xyz="0 0 0.00885" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0177"/></geometry>
    </collision>
  </link>
  <joint name="thumb_j2" type="revolute">
    <!-- Allegro bus joint 14 [MAN]; link 13, 17.7 mm [URDF] -->
    <parent link="thumb_link1"/>
    <child link="thumb_link2"/>
    <origin xyz="0 0 0.0177" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.189" upper="1.644" effort="0.7" velocity="7"/>
  </joint>
  <link name="thumb_link2">
    <inertial>
      <!-- mass 0.038 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 51.4 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.0257" rpy="0 0 0"/>
      <mass value="0.047753691486019476"/>
      <inertia ixx="1.352308932872552e-05" ixy="0" ixz="0" iyy="1.2042366739972772e-05" iyz="0" izz="4.538232275630955e-06"/>
    </inertial>
    <collision name="link2">
      <!-- box 19.6 x 27.5 x 51.4 mm along the link [URDF] -->
      <origin xyz="0 0 0.0257" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0514"/></geometry>
    </collision>
  </link>
  <joint name="thumb_j3" type="revolute">
    <!-- Allegro bus joint 15 [MAN]; link 14, 51.4 mm [URDF] -->
    <parent link="thumb_link2"/>
    <child link="thumb_link3"/>
    <origin xyz="0 0 0.0514" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.162" upper="1.719" effort="0.7" velocity="7"/>
  </joint>
  <link name="thumb_link3">
    <inertial>
      <!-- mass 0.0388 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 42.3 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.02115" rpy="0 0 0"/>
      <mass value="0.048759032359409364"/>
      <inertia ixx="1.0343172269347574e-05" ixy="0" ixz="0" iyy="8.83127657346319e-06" iyz="0" izz="4.633774007749502e-06"/>
    </inertial>
    <collision name="link3">
      <!-- box 19.6 x 27.5 x 42.3 mm along the link [URDF] -->
      <origin xyz="0 0 0.02115" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0423"/></geometry>
    </collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <!-- fingertip frame: link 15 to the tip centre, 42.3 mm [URDF] -->
    <parent link="thumb_link3"/>
    <child link="thumb_tip"/>
    <origin xyz="0 0 0.0423" rpy="0 0 0"/>
  </joint>
  <link name="thumb_tip">
    <inertial>
      <!-- tip mass 0.0168 kg [URDF] x 1.256676; uniform sphere r 14 mm (estimate) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02111215834118756"/>
      <inertia ixx="1.6551932139491048e-06" ixy="0" ixz="0" iyy="1.6551932139491048e-06" iyz="0" izz="1.6551932139491048e-06"/>
    </inertial>
    <collision name="fingertip">
      <!-- contact sphere r 14 mm [MAN] centred at the tip frame [URDF] -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.014"/></geometry>
    </collision>
  </link>

  <!-- ===================== index ===================== -->
  <joint name="index_j0" type="revolute">
    <!-- Allegro bus joint 0 [MAN]; index base, rolled -5 deg; abduction about z [URDF] -->
    <parent link="palm"/>
    <child link="index_link0"/>
    <origin xyz="0 0.0435 -0.001542" rpy="-0.08726646 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
  </joint>
  <link name="index_link0">
    <inertial>
      <!-- mass 0.0119 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 16.4 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.014954445491674523"/>
      <inertia ixx="1.277620588543303e-06" ixy="0" ixz="0" iyy="8.139206199602054e-07" iyz="0" izz="1.4211832652633783e-06"/>
    </inertial>
    <collision name="link0">
      <!-- box 19.6 x 27.5 x 16.4 mm along the link [URDF] -->
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0164"/></geometry>
    </collision>
  </link>
  <joint name="index_j1" type="revolute">
    <!-- Allegro bus joint 1 [MAN]; j0 -> j1, 16.4 mm [URDF] -->
    <parent link="index_link0"/>
    <child link="index_link1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
  </joint>
  <link name="index_link1">
    <inertial>
      <!-- mass 0.065 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 54 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.08168394596292806"/>
      <inertia ixx="2.4996989213530214e-05" ixy="0" ixz="0" iyy="2.2464174259084722e-05" iyz="0" izz="7.7627657346319e-06"/>
    </inertial>
    <collision name="link1">
      <!-- box 19.6 x 27.5 x 54 mm along the link [URDF] -->
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.054"/></geometry>
    </collision>
  </link>
  <joint name="index_j2" type="revolute">
    <!-- Allegro bus joint 2 [MAN]; proximal link, 54 mm [URDF] -->
    <parent link="index_link1"/>
    <child link="index_link2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
  </joint>
  <link name="index_link2">
    <inertial>
      <!-- mass 0.0355 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 38.4 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.04461200125667609"/>
      <inertia ixx="8.293408210283798e-06" ixy="0" ixz="0" iyy="6.9101015813174136e-06" iyz="0" izz="4.239664362760498e-06"/>
    </inertial>
    <collision name="link2">
      <!-- box 19.6 x 27.5 x 38.4 mm along the link [URDF] -->
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0384"/></geometry>
    </collision>
  </link>
  <joint name="index_j3" type="revolute">
    <!-- Allegro bus joint 3 [MAN]; medial link, 38.4 mm [URDF] -->
    <parent link="index_link2"/>
    <child link="index_link3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
  </joint>
  <link name="index_link3">
    <inertial>
      <!-- mass 0.0096 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 26.7 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <mass value="0.012064090480678604"/>
      <inertia ixx="1.4769864907320136e-06" ixy="0" ixz="0" iyy="1.1029092051523718e-06" iyz="0" izz="1.1465007854225571e-06"/>
    </inertial>
    <collision name="link3">
      <!-- box 19.6 x 27.5 x 26.7 mm along the link [URDF] -->
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0267"/></geometry>
    </collision>
  </link>
  <joint name="index_tip_joint" type="fixed">
    <!-- fingertip frame: distal link to the tip centre, 26.7 mm [URDF] -->
    <parent link="index_link3"/>
    <child link="index_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <link name="index_tip">
    <inertial>
      <!-- tip mass 0.0168 kg [URDF] x 1.256676; uniform sphere r 14 mm (estimate) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02111215834118756"/>
      <inertia ixx="1.6551932139491048e-06" ixy="0" ixz="0" iyy="1.6551932139491048e-06" iyz="0" izz="1.6551932139491048e-06"/>
    </inertial>
    <collision name="fingertip">
      <!-- contact sphere r 14 mm [MAN] centred at the tip frame [URDF] -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.014"/></geometry>
    </collision>
  </link>

  <!-- ===================== middle ===================== -->
  <joint name="middle_j0" type="revolute">
    <!-- Allegro bus joint 4 [MAN]; middle base; abduction about z [URDF] -->
    <parent link="palm"/>
    <child link="middle_link0"/>
    <origin xyz="0 0 0.0007" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
  </joint>
  <link name="middle_link0">
    <inertial>
      <!-- mass 0.0119 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 16.4 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.014954445491674523"/>
      <inertia ixx="1.277620588543303e-06" ixy="0" ixz="0" iyy="8.139206199602054e-07" iyz="0" izz="1.4211832652633783e-06"/>
    </inertial>
    <collision name="link0">
      <!-- box 19.6 x 27.5 x 16.4 mm along the link [URDF] -->
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0164"/></geometry>
    </collision>
  </link>
  <joint name="middle_j1" type="revolute">
    <!-- Allegro bus joint 5 [MAN]; j0 -> j1, 16.4 mm [URDF] -->
    <parent link="middle_link0"/>
    <child link="middle_link1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
  </joint>
  <link name="middle_link1">
    <inertial>
      <!-- mass 0.065 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 54 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.08168394596292806"/>
      <inertia ixx="2.4996989213530214e-05" ixy="0" ixz="0" iyy="2.2464174259084722e-05" iyz="0" izz="7.7627657346319e-06"/>
    </inertial>
    <collision name="link1">
      <!-- box 19.6 x 27.5 x 54 mm along the link [URDF] -->
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.054"/></geometry>
    </collision>
  </link>
  <joint name="middle_j2" type="revolute">
    <!-- Allegro bus joint 6 [MAN]; proximal link, 54 mm [URDF] -->
    <parent link="middle_link1"/>
    <child link="middle_link2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
  </joint>
  <link name="middle_link2">
    <inertial>
      <!-- mass 0.0355 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 38.4 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.04461200125667609"/>
      <inertia ixx="8.293408210283798e-06" ixy="0" ixz="0" iyy="6.9101015813174136e-06" iyz="0" izz="4.239664362760498e-06"/>
    </inertial>
    <collision name="link2">
      <!-- box 19.6 x 27.5 x 38.4 mm along the link [URDF] -->
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0384"/></geometry>
    </collision>
  </link>
  <joint name="middle_j3" type="revolute">
    <!-- Allegro bus joint 7 [MAN]; medial link, 38.4 mm [URDF] -->
    <parent link="middle_link2"/>
    <child link="middle_link3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
  </joint>
  <link name="middle_link3">
    <inertial>
      <!-- mass 0.0096 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 26.7 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <mass value="0.012064090480678604"/>
      <inertia ixx="1.4769864907320136e-06" ixy="0" ixz="0" iyy="1.1029092051523718e-06" iyz="0" izz="1.1465007854225571e-06"/>
    </inertial>
    <collision name="link3">
      <!-- box 19.6 x 27.5 x 26.7 mm along the link [URDF] -->
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0267"/></geometry>
    </collision>
  </link>
  <joint name="middle_tip_joint" type="fixed">
    <!-- fingertip frame: distal link to the tip centre, 26.7 mm [URDF] -->
    <parent link="middle_link3"/>
    <child link="middle_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <link name="middle_tip">
    <inertial>
      <!-- tip mass 0.0168 kg [URDF] x 1.256676; uniform sphere r 14 mm (estimate) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02111215834118756"/>
      <inertia ixx="1.6551932139491048e-06" ixy="0" ixz="0" iyy="1.6551932139491048e-06" iyz="0" izz="1.6551932139491048e-06"/>
    </inertial>
    <collision name="fingertip">
      <!-- contact sphere r 14 mm [MAN] centred at the tip frame [URDF] -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.014"/></geometry>
    </collision>
  </link>

  <!-- ===================== ring ===================== -->
  <joint name="ring_j0" type="revolute">
    <!-- Allegro bus joint 8 [MAN]; ring base, rolled +5 deg; abduction about z [URDF] -->
    <parent link="palm"/>
    <child link="ring_link0"/>
    <origin xyz="0 -0.0435 -0.001542" rpy="0.08726646 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
  </joint>
  <link name="ring_link0">
    <inertial>
      <!-- mass 0.0119 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 16.4 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.014954445491674523"/>
      <inertia ixx="1.277620588543303e-06" ixy="0" ixz="0" iyy="8.139206199602054e-07" iyz="0" izz="1.4211832652633783e-06"/>
    </inertial>
    <collision name="link0">
      <!-- box 19.6 x 27.5 x 16.4 mm along the link [URDF] -->
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0164"/></geometry>
    </collision>
  </link>
  <joint name="ring_j1" type="revolute">
    <!-- Allegro bus joint 9 [MAN]; j0 -> j1, 16.4 mm [URDF] -->
    <parent link="ring_link0"/>
    <child link="ring_link1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
  </joint>
  <link name="ring_link1">
    <inertial>
      <!-- mass 0.065 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 54 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.08168394596292806"/>
      <inertia ixx="2.4996989213530214e-05" ixy="0" ixz="0" iyy="2.2464174259084722e-05" iyz="0" izz="7.7627657346319e-06"/>
    </inertial>
    <collision name="link1">
      <!-- box 19.6 x 27.5 x 54 mm along the link [URDF] -->
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.054"/></geometry>
    </collision>
  </link>
  <joint name="ring_j2" type="revolute">
    <!-- Allegro bus joint 10 [MAN]; proximal link, 54 mm [URDF] -->
    <parent link="ring_link1"/>
    <child link="ring_link2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
  </joint>
  <link name="ring_link2">
    <inertial>
      <!-- mass 0.0355 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 38.4 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.04461200125667609"/>
      <inertia ixx="8.293408210283798e-06" ixy="0" ixz="0" iyy="6.9101015813174136e-06" iyz="0" izz="4.239664362760498e-06"/>
    </inertial>
    <collision name="link2">
      <!-- box 19.6 x 27.5 x 38.4 mm along the link [URDF] -->
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0384"/></geometry>
    </collision>
  </link>
  <joint name="ring_j3" type="revolute">
    <!-- Allegro bus joint 11 [MAN]; medial link, 38.4 mm [URDF] -->
    <parent link="ring_link2"/>
    <child link="ring_link3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- limits [URDF]; effort 0.7 N m [MAN]; velocity [URDF] -->
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
  </joint>
  <link name="ring_link3">
    <inertial>
      <!-- mass 0.0096 kg [URDF] x 1.256676; CoM and inertia of a uniform box 19.6 x 27.5 x 26.7 mm along the link [URDF] (estimate) -->
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <mass value="0.012064090480678604"/>
      <inertia ixx="1.4769864907320136e-06" ixy="0" ixz="0" iyy="1.1029092051523718e-06" iyz="0" izz="1.1465007854225571e-06"/>
    </inertial>
    <collision name="link3">
      <!-- box 19.6 x 27.5 x 26.7 mm along the link [URDF] -->
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0267"/></geometry>
    </collision>
  </link>
  <joint name="ring_tip_joint" type="fixed">
    <!-- fingertip frame: distal link to the tip centre, 26.7 mm [URDF] -->
    <parent link="ring_link3"/>
    <child link="ring_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <link name="ring_tip">
    <inertial>
      <!-- tip mass 0.0168 kg [URDF] x 1.256676; uniform sphere r 14 mm (estimate) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02111215834118756"/>
      <inertia ixx="1.6551932139491048e-06" ixy="0" ixz="0" iyy="1.6551932139491048e-06" iyz="0" izz="1.6551932139491048e-06"/>
    </inertial>
    <collision name="fingertip">
      <!-- contact sphere r 14 mm [MAN] centred at the tip frame [URDF] -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.014"/></geometry>
    </collision>
  </link>
</robot>
