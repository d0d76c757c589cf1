<?xml version="1.0"?>
<!-- A five-bar (drives 1, 2) with a third, redundant RR leg (drive 3); task x, y of the effector. Written by generate_urdf.py. -->
<robot name="five_bar_3leg">
  <link name="base"/>
  <joint name="drive1" type="revolute">
    <parent link="base"/>
    <child link="link1_1"/>
    <origin xyz="2.4492935982947065e-17 -0.4 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link1_1">
    <inertial>
      <origin xyz="0.15 0.0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0075" ixy="0" ixz="0" iyy="0.0075" iyz="0" izz="0.0075"/>
    </inertial>
  </link>
  <joint name="elbow1" type="revolute">
    <parent link="link1_1"/>
    <child link="link2_1"/>
    <origin xyz="0.3 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link2_1">
    <inertial>
      <origin xyz="0.175 0.0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.008166666666666666" ixy="0" ixz="0" iyy="0.008166666666666666" iyz="0" izz="0.008166666666666666"/>
    </inertial>
  </link>
  <joint name="effector_fixed" type="fixed">
    <parent link="link2_1"/>
    <child link="effector"/>
    <origin xyz="0.35 0.0 0" rpy="0 0 0.0"/>
  </joint>
  <link name="effector">
    <inertial>
      <origin xyz="0.0 0.0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="drive2" type="revolute">
    <parent link="base"/>
    <child link="link1_2"/>
    <origin xyz="0.3464101615137755 0.19999999999999998 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link1_2">
    <inertial>
      <origin xyz="0.15 0.0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0075" ixy="0" ixz="0" iyy="0.0075" iyz="0" izz="0.0075"/>
    </inertial>
  </link>
  <joint name="elbow2" type="revolute">
    <parent link="link1_2"/>
    <child link="link2_2"/>
    <origin xyz="0.3 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link2_2">
    <inertial>
      <origin xyz="0.175 0.0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.008166666666666666" ixy="0" ixz="0" iyy="0.008166666666666666" iyz="0" izz="0.008166666666666666"/>
    </inertial>
  </link>
  <joint name="tip2_fixed" type="fixed">
    <parent link="link2_2"/>
    <child link="tip2"/>
    <origin xyz="0.35 0.0 0" rpy="0 0 0.0"/>
  </joint>
  <link name="tip2"/>
  <joint name="drive3" type="revolute">
    <parent link="base"/>
    <child link="link1_3"/>
    <origin xyz="-0.3464101615137755 0.19999999999999998 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link1_3">
    <inertial>
      <origin xyz="0.15 0.0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0075" ixy="0" ixz="0" iyy="0.0075" iyz="0" izz="0.0075"/>
    </inertial>
  </link>
  <joint name="elbow3" type="revolute">
    <parent link="link1_3"/>
    <child link="link2_3"/>
    <origin xyz="0.3 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link2_3">
    <inertial>
      <origin xyz="0.175 0.0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.008166666666666666" ixy="0" ixz="0" iyy="0.008166666666666666" iyz="0" izz="0.008166666666666666"/>
    </inertial>
  </link>
  <joint name="tip3_fixed" type="fixed">
    <parent link="link2_3"/>
    <child link="tip3"/>
    <origin xyz="0.35 0.0 0" rpy="0 0 0.0"/>
  </joint>
  <link name="tip3"/>
</robot>
