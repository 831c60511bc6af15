<?xml version="1.0"?>
<!--
  DLR/HIT Hand II, right hand: the hand of Chen, Ott and Lii's virtual-spring grasp paper.
  Written for vsgrasp from the numbers in shared/reference/hands.md; every number says where it
  comes from:
    [DH]   "DH parameters and dynamics of HIT hand II" sheet (HIT, 2010/2011)
    [IROS] Liu et al., "Multisensory five-finger dexterous hand: The DLR/HIT Hand II", IROS 2008
    estimate   chosen here, with the reasoning next to it.
  Units: metres, radians, kilograms (CAD values converted from mm and kg mm^2).

  Structure [IROS]: five identical fingers on a rigid palm (no palm DOF); per finger four joints
  and three actuated coordinates, the distal joint j3 coupled 1:1 to j2 (a steel wire), so the
  hand has 20 joints and 15 actuated coordinates.

  Kinematics [DH] p.2, modified (Craig) DH: frame i follows frame i-1 by
      T_i = Rx(alpha) Tx(a) Rz(theta_i + phi) Tz(D),
  frames 0..3 being the joints j0 (abduction), j1 (flexion), j2, j3 and frame 4 the fingertip.
  Since Rz(theta) commutes with Rz(phi) and Tz(D), T_i = [Rx(alpha) Tx(a) Rz(phi) Tz(D)] Rz(theta_i):
  each joint's <origin> is the bracket (xyz = (a, -D sin alpha, D cos alpha), R = Rx(alpha) Rz(phi))
  and its axis is z, so the URDF link <finger>_link<i> frame IS DH frame i at every joint angle,
  and the fixed joint to <finger>_tip gives DH frame 4. At theta = 0 the finger is straight,
  105 mm from the finger base to the fingertip frame, along the finger base x axis.

  Finger base transforms [DH] p.3-4 (hand base -> finger base, the rotation rows given to 6
  decimals): the translation is used as printed; the rotation is the nearest rotation matrix
  (polar factor) of the printed rows, written as rpy with full double precision.

  Fingertip: the link <finger>_tip (DH frame 4, z along the distal link axis pointing out of the
  finger) carries the contact sphere <collision name="fingertip">, radius 9.3 mm fitted to the
  21 x 24 mm rounded cap (estimate from a public fingertip mesh, hands.md), centred on the distal
  axis 9.3 mm short of the fingertip frame, so the apex of the cap is the DH fingertip point.
  The tip link has no mass of its own (the CAD distal link includes the fingertip).

  Masses: links 1-3 from CAD [DH] p.7-9, given in the link's DH frame, which is the URDF link
  frame here. Link 0 (between j0 and j1, same origin) is the small universal-joint cross piece:
  5 g with the inertia of a 10 mm solid sphere, an estimate (a simulator needs a non-zero mass
  there). Palm 1.15 kg (hands.md: "about 1.15 kg"), inertia of a uniform box of the palm's
  collision box, an estimate. Note: 1.15 kg + 5 fingers x 0.0947 kg = 1.62 kg, more than the
  "about 1.5 kg" of [IROS]; the palm figure is kept as hands.md gives it.

  Joint limits: abduction j0 -15..+15 deg [DH]; flexion j1 0..85 deg, j2 = j3 0..65 deg. [DH]
  prints 5..85 and 5..65 deg; the lower limits here are 0 (the straight finger), as in the other
  public models of this hand, because the paper's hand opens 120 mm between thumb and fingers
  (Chen, Ott and Lii, sec. 4) and this model reaches that only with the fingers straight: the
  thumb and index fingertip frames are 120.65 mm apart with every joint at 0, but 91.8 mm at
  the 5 deg lower limits (108 mm with thumb and index abducted apart by 15 deg each).

  Effort limits: derived from the 10 N fingertip force [IROS] times the lever arms, about
  1.15 N m (base joints j0, j1), 0.6 N m (proximal joint j2), 0.35 N m (distal joint j3):
  estimates. Velocity limits: estimate, 360 deg/s (the DLR Hand II data sheet's joint speed;
  no figure was found for the DLR/HIT II).

  Collision primitives other than the fingertip spheres are estimates: a palm box, a box for the
  thumb mount, one cylinder (r = 9 mm) per finger link 1-3, leaving 5 mm gaps at the joints.
-->
<robot name="dlr-hit-ii">
  <link name="palm">
    <inertial>
      <!-- estimate: 1.15 kg (hands.md), uniform box 35 x 105 x 85 mm at the palm collision box -->
      <origin xyz="-0.0125 -0.0025 0.0425" rpy="0 0 0"/>
      <mass value="1.15"/>
      <inertia ixx="0.001748958333333333" ixy="0" ixz="0" iyy="0.0008097916666666667" iyz="0" izz="0.001173958333333333"/>
    </inertial>
    <collision name="palm">
      <!-- estimate: palm block below the finger bases (z 0..85 mm), inner face at x = +5 mm (fingers flex towards +x) -->
      <origin xyz="-0.0125 -0.0025 0.0425" rpy="0 0 0"/>
      <geometry><box size="0.035 0.105 0.085"/></geometry>
    </collision>
    <collision name="thumb_mount">
      <!-- estimate: bracket from the palm's inner face towards the thumb base -->
      <origin xyz="0.025 0.042 0.068" rpy="0 0 0"/>
      <geometry><box size="0.04 0.025 0.025"/></geometry>
    </collision>
  </link>

  <!-- ===================== thumb ===================== -->
  <joint name="thumb_j0" type="revolute">
    <!-- abduction, DH frame 0 (D = a = alpha = phi = 0) [DH] p.2 -->
    <parent link="palm"/>
    <child link="thumb_link0"/>
    <!-- finger base [DH] p.3-4: p as printed; rpy of the orthonormalised rotation rows -->
    <origin xyz="0.062569057 0.044544548 0.080044647" rpy="0.22580400638780068 -1.0836558466290283 0.4113600516535849"/>
    <axis xyz="0 0 1"/>
    <!-- limits -15..+15 deg [DH]; effort 1.15 N m estimate (base); velocity estimate -->
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="1.15" velocity="6.283185307179586"/>
  </joint>
  <link name="thumb_link0">
    <inertial>
      <!-- estimate: 5 g cross piece between j0 and j1 (same origin), inertia of a 10 mm solid sphere; no collision geometry (it sits inside the finger base) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2e-07" ixy="0" ixz="0" iyy="2e-07" iyz="0" izz="2e-07"/>
    </inertial>
  </link>
  <joint name="thumb_j1" type="revolute">
    <!-- flexion, DH frame 1: alpha = pi/2 [DH] p.2 -->
    <parent link="thumb_link0"/>
    <child link="thumb_link1"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits 0..85 deg (not [DH]'s 5 deg lower limit: see the header); effort 1.15 N m estimate (base); velocity estimate -->
    <limit lower="0" upper="1.4835298641951802" effort="1.15" velocity="6.283185307179586"/>
  </joint>
  <link name="thumb_link1">
    <inertial>
      <!-- CAD proximal link [DH] p.7, in DH frame 1 = this link frame: mass 0.044370598 kg, CoM 30.1645, -1.0131, 0.5081 mm, inertia about the CoM 4.5023 -0.4481 -0.2599 / 8.6611 -0.0058 / 10.106 kg mm^2 -->
      <origin xyz="0.0301645 -0.0010131 0.0005081" rpy="0 0 0"/>
      <mass value="0.044370598"/>
      <inertia ixx="4.5023e-06" ixy="-4.481e-07" ixz="-2.599e-07" iyy="8.6611e-06" iyz="-5.8e-09" izz="1.0106e-05"/>
    </inertial>
    <collision name="proximal">
      <!-- estimate: r 9 mm along x, 5..50 mm of the 55 mm link -->
      <origin xyz="0.0275 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.009" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="thumb_j2" type="revolute">
    <!-- DH frame 2: a = 55 mm (proximal link) [DH] p.2 -->
    <parent link="thumb_link1"/>
    <child link="thumb_link2"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits 0..65 deg (not [DH]'s 5 deg lower limit: see the header); effort 0.6 N m estimate (proximal); velocity estimate -->
    <limit lower="0" upper="1.1344640137963142" effort="0.6" velocity="6.283185307179586"/>
  </joint>
  <link name="thumb_link2">
    <inertial>
      <!-- CAD medial link [DH] p.8, in DH frame 2 = this link frame: mass 0.027110192 kg, CoM 5.7272, -1.6164, -1.1568 mm, inertia about the CoM 2.1829 0.1551 -0.036 / 3.29 0.0076 / 3.4692 kg mm^2 -->
      <origin xyz="0.0057272 -0.0016164 -0.0011568" rpy="0 0 0"/>
      <mass value="0.027110192"/>
      <inertia ixx="2.1829e-06" ixy="1.551e-07" ixz="-3.6e-08" iyy="3.29e-06" iyz="7.6e-09" izz="3.4692e-06"/>
    </inertial>
    <collision name="medial">
      <!-- estimate: r 9 mm along x, 5..20 mm of the 25 mm link -->
      <origin xyz="0.0125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.009" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="thumb_j3" type="revolute">
    <!-- DH frame 3: a = 25 mm (medial link), phi = -pi/2 [DH] p.2 -->
    <parent link="thumb_link2"/>
    <child link="thumb_link3"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <!-- coupled 1:1 to j2 by a steel wire [IROS] -->
    <mimic joint="thumb_j2" multiplier="1" offset="0"/>
    <!-- limits 0..65 deg (not [DH]'s 5 deg lower limit: see the header), = j2; effort 0.35 N m estimate (distal); velocity estimate -->
    <limit lower="0" upper="1.1344640137963142" effort="0.35" velocity="6.283185307179586"/>
  </joint>
  <link name="thumb_link3">
    <inertial>
      <!-- CAD distal link [DH] p.9, in DH frame 3 = this link frame: mass 0.018179709 kg, CoM -0.8335, 6.1008, 1.7728 mm, inertia about the CoM 1.8529 0.066 -0.0276 / 0.7762 0.1918 / 1.8946 kg mm^2 -->
      <origin xyz="-0.0008335 0.0061008 0.0017728" rpy="0 0 0"/>
      <mass value="0.018179709"/>
      <inertia ixx="1.8529e-06" ixy="6.6e-08" ixz="-2.76e-08" iyy="7.762e-07" iyz="1.918e-07" izz="1.8946e-06"/>
    </inertial>
    <collision name="distal">
      <!-- estimate: r 9 mm along y (the distal link axis), from 3 mm to the fingertip sphere centre at 15.7 mm -->
      <origin xyz="0 0.00935 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.0127"/></geometry>
    </collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <!-- DH frame 4 (fingertip): D = 25 mm, phi = pi, alpha = -pi/2 [DH] p.2;
         xyz = (a, -D sin(alpha), D cos(alpha)), Rx(-pi/2) Rz(pi) = rpy (pi/2, 0, pi) -->
    <parent link="thumb_link3"/>
    <child link="thumb_tip"/>
    <origin xyz="0 0.025 0" rpy="1.5707963267948966 0 3.141592653589793"/>
  </joint>
  <link name="thumb_tip">
    <collision name="fingertip">
      <!-- contact sphere r 9.3 mm (estimate, hands.md), centre on the distal axis (tip z)
           9.3 mm short of the fingertip frame: the cap apex is the DH fingertip point -->
      <origin xyz="0 0 -0.0093" rpy="0 0 0"/>
      <geometry><sphere radius="0.0093"/></geometry>
    </collision>
  </link>

  <!-- ===================== index ===================== -->
  <joint name="index_j0" type="revolute">
    <!-- abduction, DH frame 0 (D = a = alpha = phi = 0) [DH] p.2 -->
    <parent link="palm"/>
    <child link="index_link0"/>
    <!-- finger base [DH] p.3-4: p as printed; rpy of the orthonormalised rotation rows -->
    <origin xyz="-0.002529881 0.036800135 0.108743545" rpy="3.0543259610297704 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits -15..+15 deg [DH]; effort 1.15 N m estimate (base); velocity estimate -->
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="1.15" velocity="6.283185307179586"/>
  </joint>
  <link name="index_link0">
    <inertial>
      <!-- estimate: 5 g cross piece between j0 and j1 (same origin), inertia of a 10 mm solid sphere; no collision geometry (it sits inside the finger base) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2e-07" ixy="0" ixz="0" iyy="2e-07" iyz="0" izz="2e-07"/>
    </inertial>
  </link>
  <joint name="index_j1" type="revolute">
    <!-- flexion, DH frame 1: alpha = pi/2 [DH] p.2 -->
    <parent link="index_link0"/>
    <child link="index_link1"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits 0..85 deg (not [DH]'s 5 deg lower limit: see the header); effort 1.15 N m estimate (base); velocity estimate -->
    <limit lower="0" upper="1.4835298641951802" effort="1.15" velocity="6.283185307179586"/>
  </joint>
  <link name="index_link1">
    <inertial>
      <!-- CAD proximal link [DH] p.7, in DH frame 1 = this link frame: mass 0.044370598 kg, CoM 30.1645, -1.0131, 0.5081 mm, inertia about the CoM 4.5023 -0.4481 -0.2599 / 8.6611 -0.0058 / 10.106 kg mm^2 -->
      <origin xyz="0.0301645 -0.0010131 0.0005081" rpy="0 0 0"/>
      <mass value="0.044370598"/>
      <inertia ixx="4.5023e-06" ixy="-4.481e-07" ixz="-2.599e-07" iyy="8.6611e-06" iyz="-5.8e-09" izz="1.0106e-05"/>
    </inertial>
    <collision name="proximal">
      <!-- estimate: r 9 mm along x, 5..50 mm of the 55 mm link -->
      <origin xyz="0.0275 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.009" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="index_j2" type="revolute">
    <!-- DH frame 2: a = 55 mm (proximal link) [DH] p.2 -->
    <parent link="index_link1"/>
    <child link="index_link2"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits 0..65 deg (not [DH]'s 5 deg lower limit: see the header); effort 0.6 N m estimate (proximal); velocity estimate -->
    <limit lower="0" upper="1.1344640137963142" effort="0.6" velocity="6.283185307179586"/>
  </joint>
  <link name="index_link2">
    <inertial>
      <!-- CAD medial link [DH] p.8, in DH frame 2 = this link frame: mass 0.027110192 kg, CoM 5.7272, -1.6164, -1.1568 mm, inertia about the CoM 2.1829 0.1551 -0.036 / 3.29 0.0076 / 3.4692 kg mm^2 -->
      <origin xyz="0.0057272 -0.0016164 -0.0011568" rpy="0 0 0"/>
      <mass value="0.027110192"/>
      <inertia ixx="2.1829e-06" ixy="1.551e-07" ixz="-3.6e-08" iyy="3.29e-06" iyz="7.6e-09" izz="3.4692e-06"/>
    </inertial>
    <collision name="medial">
      <!-- estimate: r 9 mm along x, 5..20 mm of the 25 mm link -->
      <origin xyz="0.0125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.009" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="index_j3" type="revolute">
    <!-- DH frame 3: a = 25 mm (medial link), phi = -pi/2 [DH] p.2 -->
    <parent link="index_link2"/>
    <child link="index_link3"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <!-- coupled 1:1 to j2 by a steel wire [IROS] -->
    <mimic joint="index_j2" multiplier="1" offset="0"/>
    <!-- limits 0..65 deg (not [DH]'s 5 deg lower limit: see the header), = j2; effort 0.35 N m estimate (distal); velocity estimate -->
    <limit lower="0" upper="1.1344640137963142" effort="0.35" velocity="6.283185307179586"/>
  </joint>
  <link name="index_link3">
    <inertial>
      <!-- CAD distal link [DH] p.9, in DH frame 3 = this link frame: mass 0.018179709 kg, CoM -0.8335, 6.1008, 1.7728 mm, inertia about the CoM 1.8529 0.066 -0.0276 / 0.7762 0.1918 / 1.8946 kg mm^2 -->
      <origin xyz="-0.0008335 0.0061008 0.0017728" rpy="0 0 0"/>
      <mass value="0.018179709"/>
      <inertia ixx="1.8529e-06" ixy="6.6e-08" ixz="-2.76e-08" iyy="7.762e-07" iyz="1.918e-07" izz="1.8946e-06"/>
    </inertial>
    <collision name="distal">
      <!-- estimate: r 9 mm along y (the distal link axis), from 3 mm to the fingertip sphere centre at 15.7 mm -->
      <origin xyz="0 0.00935 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.0127"/></geometry>
    </collision>
  </link>
  <joint name="index_tip_joint" type="fixed">
    <!-- DH frame 4 (fingertip): D = 25 mm, phi = pi, alpha = -pi/2 [DH] p.2;
         xyz = (a, -D sin(alpha), D cos(alpha)), Rx(-pi/2) Rz(pi) = rpy (pi/2, 0, pi) -->
    <parent link="index_link3"/>
    <child link="index_tip"/>
    <origin xyz="0 0.025 0" rpy="1.5707963267948966 0 3.141592653589793"/>
  </joint>
  <link name="index_tip">
    <collision name="fingertip">
      <!-- contact sphere r 9.3 mm (estimate, hands.md), centre on the distal axis (tip z)
           9.3 mm short of the fingertip frame: the cap apex is the DH fingertip point -->
      <origin xyz="0 0 -0.0093" rpy="0 0 0"/>
      <geometry><sphere radius="0.0093"/></geometry>
    </collision>
  </link>

  <!-- ===================== middle ===================== -->
  <joint name="middle_j0" type="revolute">
    <!-- abduction, DH frame 0 (D = a = alpha = phi = 0) [DH] p.2 -->
    <parent link="palm"/>
    <child link="middle_link0"/>
    <!-- finger base [DH] p.3-4: p as printed; rpy of the orthonormalised rotation rows -->
    <origin xyz="-0.0037 0.01 0.119043545" rpy="-3.141592653589793 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits -15..+15 deg [DH]; effort 1.15 N m estimate (base); velocity estimate -->
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="1.15" velocity="6.283185307179586"/>
  </joint>
  <link name="middle_link0">
    <inertial>
      <!-- estimate: 5 g cross piece between j0 and j1 (same origin), inertia of a 10 mm solid sphere; no collision geometry (it sits inside the finger base) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2e-07" ixy="0" ixz="0" iyy="2e-07" iyz="0" izz="2e-07"/>
    </inertial>
  </link>
  <joint name="middle_j1" type="revolute">
    <!-- flexion, DH frame 1: alpha = pi/2 [DH] p.2 -->
    <parent link="middle_link0"/>
    <child link="middle_link1"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits 0..85 deg (not [DH]'s 5 deg lower limit: see the header); effort 1.15 N m estimate (base); velocity estimate -->
    <limit lower="0" upper="1.4835298641951802" effort="1.15" velocity="6.283185307179586"/>
  </joint>
  <link name="middle_link1">
    <inertial>
      <!-- CAD proximal link [DH] p.7, in DH frame 1 = this link frame: mass 0.044370598 kg, CoM 30.1645, -1.0131, 0.5081 mm, inertia about the CoM 4.5023 -0.4481 -0.2599 / 8.6611 -0.0058 / 10.106 kg mm^2 -->
      <origin xyz="0.0301645 -0.0010131 0.0005081" rpy="0 0 0"/>
      <mass value="0.044370598"/>
      <inertia ixx="4.5023e-06" ixy="-4.481e-07" ixz="-2.599e-07" iyy="8.6611e-06" iyz="-5.8e-09" izz="1.0106e-05"/>
    </inertial>
    <collision name="proximal">
      <!-- estimate: r 9 mm along x, 5..50 mm of the 55 mm link -->
      <origin xyz="0.0275 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.009" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="middle_j2" type="revolute">
    <!-- DH frame 2: a = 55 mm (proximal link) [DH] p.2 -->
    <parent link="middle_link1"/>
    <child link="middle_link2"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits 0..65 deg (not [DH]'s 5 deg lower limit: see the header); effort 0.6 N m estimate (proximal); velocity estimate -->
    <limit lower="0" upper="1.1344640137963142" effort="0.6" velocity="6.283185307179586"/>
  </joint>
  <link name="middle_link2">
    <inertial>
      <!-- CAD medial link [DH] p.8, in DH frame 2 = this link frame: mass 0.027110192 kg, CoM 5.7272, -1.6164, -1.1568 mm, inertia about the CoM 2.1829 0.1551 -0.036 / 3.29 0.0076 / 3.4692 kg mm^2 -->
      <origin xyz="0.0057272 -0.0016164 -0.0011568" rpy="0 0 0"/>
      <mass value="0.027110192"/>
      <inertia ixx="2.1829e-06" ixy="1.551e-07" ixz="-3.6e-08" iyy="3.29e-06" iyz="7.6e-09" izz="3.4692e-06"/>
    </inertial>
    <collision name="medial">
      <!-- estimate: r 9 mm along x, 5..20 mm of the 25 mm link -->
      <origin xyz="0.0125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.009" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="middle_j3" type="revolute">
    <!-- DH frame 3: a = 25 mm (medial link), phi = -pi/2 [DH] p.2 -->
    <parent link="middle_link2"/>
    <child link="middle_link3"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <!-- coupled 1:1 to j2 by a steel wire [IROS] -->
    <mimic joint="middle_j2" multiplier="1" offset="0"/>
    <!-- limits 0..65 deg (not [DH]'s 5 deg lower limit: see the header), = j2; effort 0.35 N m estimate (distal); velocity estimate -->
    <limit lower="0" upper="1.1344640137963142" effort="0.35" velocity="6.283185307179586"/>
  </joint>
  <link name="middle_link3">
    <inertial>
      <!-- CAD distal link [DH] p.9, in DH frame 3 = this link frame: mass 0.018179709 kg, CoM -0.8335, 6.1008, 1.7728 mm, inertia about the CoM 1.8529 0.066 -0.0276 / 0.7762 0.1918 / 1.8946 kg mm^2 -->
      <origin xyz="-0.0008335 0.0061008 0.0017728" rpy="0 0 0"/>
      <mass value="0.018179709"/>
      <inertia ixx="1.8529e-06" ixy="6.6e-08" ixz="-2.76e-08" iyy="7.762e-07" iyz="1.918e-07" izz="1.8946e-06"/>
    </inertial>
    <collision name="distal">
      <!-- estimate: r 9 mm along y (the distal link axis), from 3 mm to the fingertip sphere centre at 15.7 mm -->
      <origin xyz="0 0.00935 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.0127"/></geometry>
    </collision>
  </link>
  <joint name="middle_tip_joint" type="fixed">
    <!-- DH frame 4 (fingertip): D = 25 mm, phi = pi, alpha = -pi/2 [DH] p.2;
         xyz = (a, -D sin(alpha), D cos(alpha)), Rx(-pi/2) Rz(pi) = rpy (pi/2, 0, pi) -->
    <parent link="middle_link3"/>
    <child link="middle_tip"/>
    <origin xyz="0 0.025 0" rpy="1.5707963267948966 0 3.141592653589793"/>
  </joint>
  <link name="middle_tip">
    <collision name="fingertip">
      <!-- contact sphere r 9.3 mm (estimate, hands.md), centre on the distal axis (tip z)
           9.3 mm short of the fingertip frame: the cap apex is the DH fingertip point -->
      <origin xyz="0 0 -0.0093" rpy="0 0 0"/>
      <geometry><sphere radius="0.0093"/></geometry>
    </collision>
  </link>

  <!-- ===================== ring ===================== -->
  <joint name="ring_j0" type="revolute">
    <!-- abduction, DH frame 0 (D = a = alpha = phi = 0) [DH] p.2 -->
    <parent link="palm"/>
    <child link="ring_link0"/>
    <!-- finger base [DH] p.3-4: p as printed; rpy of the orthonormalised rotation rows -->
    <origin xyz="-0.002529881 -0.016800135 0.114043545" rpy="-3.0543259610297704 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits -15..+15 deg [DH]; effort 1.15 N m estimate (base); velocity estimate -->
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="1.15" velocity="6.283185307179586"/>
  </joint>
  <link name="ring_link0">
    <inertial>
      <!-- estimate: 5 g cross piece between j0 and j1 (same origin), inertia of a 10 mm solid sphere; no collision geometry (it sits inside the finger base) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2e-07" ixy="0" ixz="0" iyy="2e-07" iyz="0" izz="2e-07"/>
    </inertial>
  </link>
  <joint name="ring_j1" type="revolute">
    <!-- flexion, DH frame 1: alpha = pi/2 [DH] p.2 -->
    <parent link="ring_link0"/>
    <child link="ring_link1"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits 0..85 deg (not [DH]'s 5 deg lower limit: see the header); effort 1.15 N m estimate (base); velocity estimate -->
    <limit lower="0" upper="1.4835298641951802" effort="1.15" velocity="6.283185307179586"/>
  </joint>
  <link name="ring_link1">
    <inertial>
      <!-- CAD proximal link [DH] p.7, in DH frame 1 = this link frame: mass 0.044370598 kg, CoM 30.1645, -1.0131, 0.5081 mm, inertia about the CoM 4.5023 -0.4481 -0.2599 / 8.6611 -0.0058 / 10.106 kg mm^2 -->
      <origin xyz="0.0301645 -0.0010131 0.0005081" rpy="0 0 0"/>
      <mass value="0.044370598"/>
      <inertia ixx="4.5023e-06" ixy="-4.481e-07" ixz="-2.599e-07" iyy="8.6611e-06" iyz="-5.8e-09" izz="1.0106e-05"/>
    </inertial>
    <collision name="proximal">
      <!-- estimate: r 9 mm along x, 5..50 mm of the 55 mm link -->
      <origin xyz="0.0275 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.009" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="ring_j2" type="revolute">
    <!-- DH frame 2: a = 55 mm (proximal link) [DH] p.2 -->
    <parent link="ring_link1"/>
    <child link="ring_link2"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits 0..65 deg (not [DH]'s 5 deg lower limit: see the header); effort 0.6 N m estimate (proximal); velocity estimate -->
    <limit lower="0" upper="1.1344640137963142" effort="0.6" velocity="6.283185307179586"/>
  </joint>
  <link name="ring_link2">
    <inertial>
      <!-- CAD medial link [DH] p.8, in DH frame 2 = this link frame: mass 0.027110192 kg, CoM 5.7272, -1.6164, -1.1568 mm, inertia about the CoM 2.1829 0.1551 -0.036 / 3.29 0.0076 / 3.4692 kg mm^2 -->
      <origin xyz="0.0057272 -0.0016164 -0.0011568" rpy="0 0 0"/>
      <mass value="0.027110192"/>
      <inertia ixx="2.1829e-06" ixy="1.551e-07" ixz="-3.6e-08" iyy="3.29e-06" iyz="7.6e-09" izz="3.4692e-06"/>
    </inertial>
    <collision name="medial">
      <!-- estimate: r 9 mm along x, 5..20 mm of the 25 mm link -->
      <origin xyz="0.0125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.009" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="ring_j3" type="revolute">
    <!-- DH frame 3: a = 25 mm (medial link), phi = -pi/2 [DH] p.2 -->
    <parent link="ring_link2"/>
    <child link="ring_link3"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <!-- coupled 1:1 to j2 by a steel wire [IROS] -->
    <mimic joint="ring_j2" multiplier="1" offset="0"/>
    <!-- limits 0..65 deg (not [DH]'s 5 deg lower limit: see the header), = j2; effort 0.35 N m estimate (distal); velocity estimate -->
    <limit lower="0" upper="1.1344640137963142" effort="0.35" velocity="6.283185307179586"/>
  </joint>
  <link name="ring_link3">
    <inertial>
      <!-- CAD distal link [DH] p.9, in DH frame 3 = this link frame: mass 0.018179709 kg, CoM -0.8335, 6.1008, 1.7728 mm, inertia about the CoM 1.8529 0.066 -0.0276 / 0.7762 0.1918 / 1.8946 kg mm^2 -->
      <origin xyz="-0.0008335 0.0061008 0.0017728" rpy="0 0 0"/>
      <mass value="0.018179709"/>
      <inertia ixx="1.8529e-06" ixy="6.6e-08" ixz="-2.76e-08" iyy="7.762e-07" iyz="1.918e-07" izz="1.8946e-06"/>
    </inertial>
    <collision name="distal">
      <!-- estimate: r 9 mm along y (the distal link axis), from 3 mm to the fingertip sphere centre at 15.7 mm -->
      <origin xyz="0 0.00935 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.0127"/></geometry>
    </collision>
  </link>
  <joint name="ring_tip_joint" type="fixed">
    <!-- DH frame 4 (fingertip): D = 25 mm, phi = pi, alpha = -pi/2 [DH] p.2;
         xyz = (a, -D sin(alpha), D cos(alpha)), Rx(-pi/2) Rz(pi) = rpy (pi/2, 0, pi) -->
    <parent link="ring_link3"/>
    <child link="ring_tip"/>
    <origin xyz="0 0.025 0" rpy="1.5707963267948966 0 3.141592653589793"/>
  </joint>
  <link name="ring_tip">
    <collision name="fingertip">
      <!-- contact sphere r 9.3 mm (estimate, hands.md), centre on the distal axis (tip z)
           9.3 mm short of the fingertip frame: the cap apex is the DH fingertip point -->
      <origin xyz="0 0 -0.0093" rpy="0 0 0"/>
      <geometry><sphere radius="0.0093"/></geometry>
    </collision>
  </link>

  <!-- ===================== little ===================== -->
  <joint name="little_j0" type="revolute">
    <!-- abduction, DH frame 0 (D = a = alpha = phi = 0) [DH] p.2 -->
    <parent link="palm"/>
    <child link="little_link0"/>
    <!-- finger base [DH] p.3-4: p as printed; rpy of the orthonormalised rotation rows -->
    <origin xyz="0.000971571 -0.043396306 0.095043545" rpy="-2.9670599462470646 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits -15..+15 deg [DH]; effort 1.15 N m estimate (base); velocity estimate -->
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="1.15" velocity="6.283185307179586"/>
  </joint>
  <link name="little_link0">
    <inertial>
      <!-- estimate: 5 g cross piece between j0 and j1 (same origin), inertia of a 10 mm solid sphere; no collision geometry (it sits inside the finger base) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2e-07" ixy="0" ixz="0" iyy="2e-07" iyz="0" izz="2e-07"/>
    </inertial>
  </link>
  <joint name="little_j1" type="revolute">
    <!-- flexion, DH frame 1: alpha = pi/2 [DH] p.2 -->
    <parent link="little_link0"/>
    <child link="little_link1"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits 0..85 deg (not [DH]'s 5 deg lower limit: see the header); effort 1.15 N m estimate (base); velocity estimate -->
    <limit lower="0" upper="1.4835298641951802" effort="1.15" velocity="6.283185307179586"/>
  </joint>
  <link name="little_link1">
    <inertial>
      <!-- CAD proximal link [DH] p.7, in DH frame 1 = this link frame: mass 0.044370598 kg, CoM 30.1645, -1.0131, 0.5081 mm, inertia about the CoM 4.5023 -0.4481 -0.2599 / 8.6611 -0.0058 / 10.106 kg mm^2 -->
      <origin xyz="0.0301645 -0.0010131 0.0005081" rpy="0 0 0"/>
      <mass value="0.044370598"/>
      <inertia ixx="4.5023e-06" ixy="-4.481e-07" ixz="-2.599e-07" iyy="8.6611e-06" iyz="-5.8e-09" izz="1.0106e-05"/>
    </inertial>
    <collision name="proximal">
      <!-- estimate: r 9 mm along x, 5..50 mm of the 55 mm link -->
      <origin xyz="0.0275 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.009" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="little_j2" type="revolute">
    <!-- DH frame 2: a = 55 mm (proximal link) [DH] p.2 -->
    <parent link="little_link1"/>
    <child link="little_link2"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- limits 0..65 deg (not [DH]'s 5 deg lower limit: see the header); effort 0.6 N m estimate (proximal); velocity estimate -->
    <limit lower="0" upper="1.1344640137963142" effort="0.6" velocity="6.283185307179586"/>
  </joint>
  <link name="little_link2">
    <inertial>
      <!-- CAD medial link [DH] p.8, in DH frame 2 = this link frame: mass 0.027110192 kg, CoM 5.7272, -1.6164, -1.1568 mm, inertia about the CoM 2.1829 0.1551 -0.036 / 3.29 0.0076 / 3.4692 kg mm^2 -->
      <origin xyz="0.0057272 -0.0016164 -0.0011568" rpy="0 0 0"/>
      <mass value="0.027110192"/>
      <inertia ixx="2.1829e-06" ixy="1.551e-07" ixz="-3.6e-08" iyy="3.29e-06" iyz="7.6e-09" izz="3.4692e-06"/>
    </inertial>
    <collision name="medial">
      <!-- estimate: r 9 mm along x, 5..20 mm of the 25 mm link -->
      <origin xyz="0.0125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.009" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="little_j3" type="revolute">
    <!-- DH frame 3: a = 25 mm (medial link), phi = -pi/2 [DH] p.2 -->
    <parent link="little_link2"/>
    <child link="little_link3"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <!-- coupled 1:1 to j2 by a steel wire [IROS] -->
    <mimic joint="little_j2" multiplier="1" offset="0"/>
    <!-- limits 0..65 deg (not [DH]'s 5 deg lower limit: see the header), = j2; effort 0.35 N m estimate (distal); velocity estimate -->
    <limit lower="0" upper="1.1344640137963142" effort="0.35" velocity="6.283185307179586"/>
  </joint>
  <link name="little_link3">
    <inertial>
      <!-- CAD distal link [DH] p.9, in DH frame 3 = this link frame: mass 0.018179709 kg, CoM -0.8335, 6.1008, 1.7728 mm, inertia about the CoM 1.8529 0.066 -0.0276 / 0.7762 0.1918 / 1.8946 kg mm^2 -->
      <origin xyz="-0.0008335 0.0061008 0.0017728" rpy="0 0 0"/>
      <mass value="0.018179709"/>
      <inertia ixx="1.8529e-06" ixy="6.6e-08" ixz="-2.76e-08" iyy="7.762e-07" iyz="1.918e-07" izz="1.8946e-06"/>
    </inertial>
    <collision name="distal">
      <!-- estimate: r 9 mm along y (the distal link axis), from 3 mm to the fingertip sphere centre at 15.7 mm -->
      <origin xyz="0 0.00935 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.0127"/></geometry>
    </collision>
  </link>
  <joint name="little_tip_joint" type="fixed">
    <!-- DH frame 4 (fingertip): D = 25 mm, phi = pi, alpha = -pi/2 [DH] p.2;
         xyz = (a, -D sin(alpha), D cos(alpha)), Rx(-pi/2) Rz(pi) = rpy (pi/2, 0, pi) -->
    <parent link="little_link3"/>
    <child link="little_tip"/>
    <origin xyz="0 0.025 0" rpy="1.5707963267948966 0 3.141592653589793"/>
  </joint>
  <link name="little_tip">
    <collision name="fingertip">
      <!-- contact sphere r 9.3 mm (estimate, hands.md), centre on the distal axis (tip z)
           9.3 mm short of the fingertip frame: the cap apex is the DH fingertip point -->
      <origin xyz="0 0 -0.0093" rpy="0 0 0"/>
      <geometry><sphere radius="0.0093"/></geometry>
    </collision>
  </link>
</robot>
