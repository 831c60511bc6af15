<?xml version="1.0"?>
<!-- vsgrasp sim test model: a DLR/HIT II-like right hand built from the numbers of
     shared/reference/hands.md ([DH] sheet: modified DH steps, finger base transforms, link
     mass properties). The j0 link is massless on purpose (the plant must cope with it). -->
<robot name="dlr_like_test_hand">
  <link name="palm">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.15"/><inertia ixx="2.0e-3" ixy="0" ixz="0" iyy="2.0e-3" iyz="0" izz="1.5e-3"/></inertial>
    <collision name="palm"><origin xyz="0.005 0 0.05"/><geometry><box size="0.03 0.10 0.10"/></geometry></collision>
  </link>
  <link name="thumb_base"/>
  <joint name="thumb_base_joint" type="fixed"><parent link="palm"/><child link="thumb_base"/>
    <origin xyz="0.062569057 0.044544548 0.080044647" rpy="0.225804176 -1.083655820 0.411359803"/></joint>
  <link name="thumb_j0link"/>
  <joint name="thumb_j0" type="revolute"><parent link="thumb_base"/><child link="thumb_j0link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.2617994" upper="0.2617994" effort="1.15" velocity="3"/></joint>
  <link name="thumb_proximal">
    <inertial><origin xyz="0.0301645 -0.0010131 0.0005081"/><mass value="0.044370598"/>
      <inertia ixx="4.5023e-06" ixy="-4.4810e-07" ixz="-2.5990e-07" iyy="8.6611e-06" iyz="-5.8000e-09" izz="1.0106e-05"/></inertial>
    <collision name="proximal"><origin xyz="0.0275 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.008" length="0.045"/></geometry></collision>
  </link>
  <joint name="thumb_j1" type="revolute"><parent link="thumb_j0link"/><child link="thumb_proximal"/>
    <origin xyz="0 0 0" rpy="1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.4835299" effort="1.15" velocity="3"/></joint>
  <link name="thumb_medial">
    <inertial><origin xyz="0.0057272 -0.0016164 -0.0011568"/><mass value="0.027110192"/>
      <inertia ixx="2.1829e-06" ixy="1.5510e-07" ixz="-3.6000e-08" iyy="3.2900e-06" iyz="7.6000e-09" izz="3.4692e-06"/></inertial>
  </link>
  <joint name="thumb_j2" type="revolute"><parent link="thumb_proximal"/><child link="thumb_medial"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.1344640" effort="0.6" velocity="3"/></joint>
  <link name="thumb_distal">
    <inertial><origin xyz="-0.0008335 0.0061008 0.0017728"/><mass value="0.018179709"/>
      <inertia ixx="1.8529e-06" ixy="6.6000e-08" ixz="-2.7600e-08" iyy="7.7620e-07" iyz="1.9180e-07" izz="1.8946e-06"/></inertial>
  </link>
  <joint name="thumb_j3" type="revolute"><parent link="thumb_medial"/><child link="thumb_distal"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.5707963268"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.1344640" effort="0.35" velocity="3"/>
    <mimic joint="thumb_j2" multiplier="1" offset="0"/></joint>
  <link name="thumb_tip">
    <collision name="fingertip"><origin xyz="0 0 -0.0093"/><geometry><sphere radius="0.0093"/></geometry></collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed"><parent link="thumb_distal"/><child link="thumb_tip"/>
    <origin xyz="0 0.025 0" rpy="1.5707963268 0 3.1415926536"/></joint>
  <link name="index_base"/>
  <joint name="index_base_joint" type="fixed"><parent link="palm"/><child link="index_base"/>
    <origin xyz="-0.002529881 0.036800135 0.108743545" rpy="0.000000000 -1.570796327 3.054325961"/></joint>
  <link name="index_j0link"/>
  <joint name="index_j0" type="revolute"><parent link="index_base"/><child link="index_j0link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.2617994" upper="0.2617994" effort="1.15" velocity="3"/></joint>
  <link name="index_proximal">
    <inertial><origin xyz="0.0301645 -0.0010131 0.0005081"/><mass value="0.044370598"/>
      <inertia ixx="4.5023e-06" ixy="-4.4810e-07" ixz="-2.5990e-07" iyy="8.6611e-06" iyz="-5.8000e-09" izz="1.0106e-05"/></inertial>
    <collision name="proximal"><origin xyz="0.0275 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.008" length="0.045"/></geometry></collision>
  </link>
  <joint name="index_j1" type="revolute"><parent link="index_j0link"/><child link="index_proximal"/>
    <origin xyz="0 0 0" rpy="1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.4835299" effort="1.15" velocity="3"/></joint>
  <link name="index_medial">
    <inertial><origin xyz="0.0057272 -0.0016164 -0.0011568"/><mass value="0.027110192"/>
      <inertia ixx="2.1829e-06" ixy="1.5510e-07" ixz="-3.6000e-08" iyy="3.2900e-06" iyz="7.6000e-09" izz="3.4692e-06"/></inertial>
  </link>
  <joint name="index_j2" type="revolute"><parent link="index_proximal"/><child link="index_medial"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.1344640" effort="0.6" velocity="3"/></joint>
  <link name="index_distal">
    <inertial><origin xyz="-0.0008335 0.0061008 0.0017728"/><mass value="0.018179709"/>
      <inertia ixx="1.8529e-06" ixy="6.6000e-08" ixz="-2.7600e-08" iyy="7.7620e-07" iyz="1.9180e-07" izz="1.8946e-06"/></inertial>
  </link>
  <joint name="index_j3" type="revolute"><parent link="index_medial"/><child link="index_distal"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.5707963268"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.1344640" effort="0.35" velocity="3"/>
    <mimic joint="index_j2" multiplier="1" offset="0"/></joint>
  <link name="index_tip">
    <collision name="fingertip"><origin xyz="0 0 -0.0093"/><geometry><sphere radius="0.0093"/></geometry></collision>
  </link>
  <joint name="index_tip_joint" type="fixed"><parent link="index_distal"/><child link="index_tip"/>
    <origin xyz="0 0.025 0" rpy="1.5707963268 0 3.1415926536"/></joint>
  <link name="middle_base"/>
  <joint name="middle_base_joint" type="fixed"><parent link="palm"/><child link="middle_base"/>
    <origin xyz="-0.003700000 0.010000000 0.119043545" rpy="0.000000000 -1.570796327 -3.141592654"/></joint>
  <link name="middle_j0link"/>
  <joint name="middle_j0" type="revolute"><parent link="middle_base"/><child link="middle_j0link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.2617994" upper="0.2617994" effort="1.15" velocity="3"/></joint>
  <link name="middle_proximal">
    <inertial><origin xyz="0.0301645 -0.0010131 0.0005081"/><mass value="0.044370598"/>
      <inertia ixx="4.5023e-06" ixy="-4.4810e-07" ixz="-2.5990e-07" iyy="8.6611e-06" iyz="-5.8000e-09" izz="1.0106e-05"/></inertial>
    <collision name="proximal"><origin xyz="0.0275 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.008" length="0.045"/></geometry></collision>
  </link>
  <joint name="middle_j1" type="revolute"><parent link="middle_j0link"/><child link="middle_proximal"/>
    <origin xyz="0 0 0" rpy="1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.4835299" effort="1.15" velocity="3"/></joint>
  <link name="middle_medial">
    <inertial><origin xyz="0.0057272 -0.0016164 -0.0011568"/><mass value="0.027110192"/>
      <inertia ixx="2.1829e-06" ixy="1.5510e-07" ixz="-3.6000e-08" iyy="3.2900e-06" iyz="7.6000e-09" izz="3.4692e-06"/></inertial>
  </link>
  <joint name="middle_j2" type="revolute"><parent link="middle_proximal"/><child link="middle_medial"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.1344640" effort="0.6" velocity="3"/></joint>
  <link name="middle_distal">
    <inertial><origin xyz="-0.0008335 0.0061008 0.0017728"/><mass value="0.018179709"/>
      <inertia ixx="1.8529e-06" ixy="6.6000e-08" ixz="-2.7600e-08" iyy="7.7620e-07" iyz="1.9180e-07" izz="1.8946e-06"/></inertial>
  </link>
  <joint name="middle_j3" type="revolute"><parent link="middle_medial"/><child link="middle_distal"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.5707963268"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.1344640" effort="0.35" velocity="3"/>
    <mimic joint="middle_j2" multiplier="1" offset="0"/></joint>
  <link name="middle_tip">
    <collision name="fingertip"><origin xyz="0 0 -0.0093"/><geometry><sphere radius="0.0093"/></geometry></collision>
  </link>
  <joint name="middle_tip_joint" type="fixed"><parent link="middle_distal"/><child link="middle_tip"/>
    <origin xyz="0 0.025 0" rpy="1.5707963268 0 3.1415926536"/></joint>
  <link name="ring_base"/>
  <joint name="ring_base_joint" type="fixed"><parent link="palm"/><child link="ring_base"/>
    <origin xyz="-0.002529881 -0.016800135 0.114043545" rpy="0.000000000 -1.570796327 -3.054325961"/></joint>
  <link name="ring_j0link"/>
  <joint name="ring_j0" type="revolute"><parent link="ring_base"/><child link="ring_j0link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.2617994" upper="0.2617994" effort="1.15" velocity="3"/></joint>
  <link name="ring_proximal">
    <inertial><origin xyz="0.0301645 -0.0010131 0.0005081"/><mass value="0.044370598"/>
      <inertia ixx="4.5023e-06" ixy="-4.4810e-07" ixz="-2.5990e-07" iyy="8.6611e-06" iyz="-5.8000e-09" izz="1.0106e-05"/></inertial>
    <collision name="proximal"><origin xyz="0.0275 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.008" length="0.045"/></geometry></collision>
  </link>
  <joint name="ring_j1" type="revolute"><parent link="ring_j0link"/><child link="ring_proximal"/>
    <origin xyz="0 0 0" rpy="1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.4835299" effort="1.15" velocity="3"/></joint>
  <link name="ring_medial">
    <inertial><origin xyz="0.0057272 -0.0016164 -0.0011568"/><mass value="0.027110192"/>
      <inertia ixx="2.1829e-06" ixy="1.5510e-07" ixz="-3.6000e-08" iyy="3.2900e-06" iyz="7.6000e-09" izz="3.4692e-06"/></inertial>
  </link>
  <joint name="ring_j2" type="revolute"><parent link="ring_proximal"/><child link="ring_medial"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.1344640" effort="0.6" velocity="3"/></joint>
  <link name="ring_distal">
    <inertial><origin xyz="-0.0008335 0.0061008 0.0017728"/><mass value="0.018179709"/>
      <inertia ixx="1.8529e-06" ixy="6.6000e-08" ixz="-2.7600e-08" iyy="7.7620e-07" iyz="1.9180e-07" izz="1.8946e-06"/></inertial>
  </link>
  <joint name="ring_j3" type="revolute"><parent link="ring_medial"/><child link="ring_distal"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.5707963268"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.1344640" effort="0.35" velocity="3"/>
    <mimic joint="ring_j2" multiplier="1" offset="0"/></joint>
  <link name="ring_tip">
    <collision name="fingertip"><origin xyz="0 0 -0.0093"/><geometry><sphere radius="0.0093"/></geometry></collision>
  </link>
  <joint name="ring_tip_joint" type="fixed"><parent link="ring_distal"/><child link="ring_tip"/>
    <origin xyz="0 0.025 0" rpy="1.5707963268 0 3.1415926536"/></joint>
  <link name="little_base"/>
  <joint name="little_base_joint" type="fixed"><parent link="palm"/><child link="little_base"/>
    <origin xyz="0.000971571 -0.043396306 0.095043545" rpy="0.000000000 -1.570796327 -2.967059946"/></joint>
  <link name="little_j0link"/>
  <joint name="little_j0" type="revolute"><parent link="little_base"/><child link="little_j0link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.2617994" upper="0.2617994" effort="1.15" velocity="3"/></joint>
  <link name="little_proximal">
    <inertial><origin xyz="0.0301645 -0.0010131 0.0005081"/><mass value="0.044370598"/>
      <inertia ixx="4.5023e-06" ixy="-4.4810e-07" ixz="-2.5990e-07" iyy="8.6611e-06" iyz="-5.8000e-09" izz="1.0106e-05"/></inertial>
    <collision name="proximal"><origin xyz="0.0275 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.008" length="0.045"/></geometry></collision>
  </link>
  <joint name="little_j1" type="revolute"><parent link="little_j0link"/><child link="little_proximal"/>
    <origin xyz="0 0 0" rpy="1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.4835299" effort="1.15" velocity="3"/></joint>
  <link name="little_medial">
    <inertial><origin xyz="0.0057272 -0.0016164 -0.0011568"/><mass value="0.027110192"/>
      <inertia ixx="2.1829e-06" ixy="1.5510e-07" ixz="-3.6000e-08" iyy="3.2900e-06" iyz="7.6000e-09" izz="3.4692e-06"/></inertial>
  </link>
  <joint name="little_j2" type="revolute"><parent link="little_proximal"/><child link="little_medial"/>
    <origin xyz="0.055 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.1344640" effort="0.6" velocity="3"/></joint>
  <link name="little_distal">
    <inertial><origin xyz="-0.0008335 0.0061008 0.0017728"/><mass value="0.018179709"/>
      <inertia ixx="1.8529e-06" ixy="6.6000e-08" ixz="-2.7600e-08" iyy="7.7620e-07" iyz="1.9180e-07" izz="1.8946e-06"/></inertial>
  </link>
  <joint name="little_j3" type="revolute"><parent link="little_medial"/><child link="little_distal"/>
    <origin xyz="0.025 0 0" rpy="0 0 -1.5707963268"/><axis xyz="0 0 1"/>
    <limit lower="0.0872665" upper="1.1344640" effort="0.35" velocity="3"/>
    <mimic joint="little_j2" multiplier="1" offset="0"/></joint>
  <link name="little_tip">
    <collision name="fingertip"><origin xyz="0 0 -0.0093"/><geometry><sphere radius="0.0093"/></geometry></collision>
  </link>
  <joint name="little_tip_joint" type="fixed"><parent link="little_distal"/><child link="little_tip"/>
    <origin xyz="0 0.025 0" rpy="1.5707963268 0 3.1415926536"/></joint>
</robot>
