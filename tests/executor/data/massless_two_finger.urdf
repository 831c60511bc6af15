<?xml version="1.0"?>
<!-- A two-finger hand whose links carry no mass: the effective mass along a spring between its
     fingertips is undefined, so a damping ratio cannot be turned into a damping value. -->
<robot name="massless-two-finger">
  <link name="palm"/>
  <joint name="thumb_j0" type="revolute">
    <parent link="palm"/>
    <child link="thumb_link0"/>
    <origin xyz="0 0.03 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="5"/>
  </joint>
  <link name="thumb_link0"/>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_link0"/>
    <child link="thumb_tip"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="thumb_tip">
    <collision name="fingertip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="index_j0" type="revolute">
    <parent link="palm"/>
    <child link="index_link0"/>
    <origin xyz="0 -0.03 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="5"/>
  </joint>
  <link name="index_link0"/>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_link0"/>
    <child link="index_tip"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="index_tip">
    <collision name="fingertip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
</robot>
