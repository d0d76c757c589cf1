<?xml version="1.0"?>
<!-- The default 4-RRR robot (docs/design.md, section 3) as a tree: leg 1 carries the platform, legs 2-4 close at the anchors. Written by generate_urdf.py. -->
<robot name="4-RRR">
  <link name="base"/>
  <joint name="drive1" type="revolute">
    <parent link="base"/>
    <child link="link1_1"/>
    <origin xyz="-0.5 -0.5 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link1_1">
    <inertial>
      <origin xyz="0.225 0.0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.03375" ixy="0" ixz="0" iyy="0.03375" iyz="0" izz="0.03375"/>
    </inertial>
  </link>
  <joint name="elbow1" type="revolute">
    <parent link="link1_1"/>
    <child link="link2_1"/>
    <origin xyz="0.45 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link2_1">
    <inertial>
      <origin xyz="0.225 0.0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0253125" ixy="0" ixz="0" iyy="0.0253125" iyz="0" izz="0.0253125"/>
    </inertial>
  </link>
  <joint name="platform_joint" type="revolute">
    <parent link="link2_1"/>
    <child link="anchor1"/>
    <origin xyz="0.45 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="anchor1"/>
  <joint name="platform_fixed" type="fixed">
    <parent link="anchor1"/>
    <child link="platform"/>
    <origin xyz="0.07071067811865475 0.07071067811865475 0" rpy="0 0 0.0"/>
  </joint>
  <link name="platform">
    <inertial>
      <origin xyz="0.0 0.0 0" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <joint name="drive2" type="revolute">
    <parent link="base"/>
    <child link="link1_2"/>
    <origin xyz="0.5 -0.5 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link1_2">
    <inertial>
      <origin xyz="0.225 0.0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.03375" ixy="0" ixz="0" iyy="0.03375" iyz="0" izz="0.03375"/>
    </inertial>
  </link>
  <joint name="elbow2" type="revolute">
    <parent link="link1_2"/>
    <child link="link2_2"/>
    <origin xyz="0.45 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link2_2">
    <inertial>
      <origin xyz="0.225 0.0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0253125" ixy="0" ixz="0" iyy="0.0253125" iyz="0" izz="0.0253125"/>
    </inertial>
  </link>
  <joint name="tip2_fixed" type="fixed">
    <parent link="link2_2"/>
    <child link="tip2"/>
    <origin xyz="0.45 0.0 0" rpy="0 0 0.0"/>
  </joint>
  <link name="tip2"/>
  <joint name="anchor2_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor2"/>
    <origin xyz="0.07071067811865475 -0.07071067811865475 0" rpy="0 0 0.0"/>
  </joint>
  <link name="anchor2"/>
  <joint name="drive3" type="revolute">
    <parent link="base"/>
    <child link="link1_3"/>
    <origin xyz="0.5 0.5 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link1_3">
    <inertial>
      <origin xyz="0.225 0.0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.03375" ixy="0" ixz="0" iyy="0.03375" iyz="0" izz="0.03375"/>
    </inertial>
  </link>
  <joint name="elbow3" type="revolute">
    <parent link="link1_3"/>
    <child link="link2_3"/>
    <origin xyz="0.45 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link2_3">
    <inertial>
      <origin xyz="0.225 0.0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0253125" ixy="0" ixz="0" iyy="0.0253125" iyz="0" izz="0.0253125"/>
    </inertial>
  </link>
  <joint name="tip3_fixed" type="fixed">
    <parent link="link2_3"/>
    <child link="tip3"/>
    <origin xyz="0.45 0.0 0" rpy="0 0 0.0"/>
  </joint>
  <link name="tip3"/>
  <joint name="anchor3_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor3"/>
    <origin xyz="0.07071067811865475 0.07071067811865475 0" rpy="0 0 0.0"/>
  </joint>
  <link name="anchor3"/>
  <joint name="drive4" type="revolute">
    <parent link="base"/>
    <child link="link1_4"/>
    <origin xyz="-0.5 0.5 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link1_4">
    <inertial>
      <origin xyz="0.225 0.0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.03375" ixy="0" ixz="0" iyy="0.03375" iyz="0" izz="0.03375"/>
    </inertial>
  </link>
  <joint name="elbow4" type="revolute">
    <parent link="link1_4"/>
    <child link="link2_4"/>
    <origin xyz="0.45 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link2_4">
    <inertial>
      <origin xyz="0.225 0.0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0253125" ixy="0" ixz="0" iyy="0.0253125" iyz="0" izz="0.0253125"/>
    </inertial>
  </link>
  <joint name="tip4_fixed" type="fixed">
    <parent link="link2_4"/>
    <child link="tip4"/>
    <origin xyz="0.45 0.0 0" rpy="0 0 0.0"/>
  </joint>
  <link name="tip4"/>
  <joint name="anchor4_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor4"/>
    <origin xyz="-0.07071067811865475 0.07071067811865475 0" rpy="0 0 0.0"/>
  </joint>
  <link name="anchor4"/>
</robot>
