<?xml version="1.0"?>
<!-- A 4-PRR robot: four linear axes (prismatic drives) in a pinwheel, each with a passive hinge, a 0.7 m link and a passive platform joint. Written by generate_urdf.py. -->
<robot name="4-PRR">
  <link name="base"/>
  <joint name="axis1" type="prismatic">
    <parent link="base"/>
    <child link="carriage1"/>
    <origin xyz="0.0 -0.5 0" rpy="0 0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="carriage1">
    <inertial>
      <origin xyz="0.0 0.0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="hinge1" type="revolute">
    <parent link="carriage1"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.35 0.0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.03266666666666666" ixy="0" ixz="0" iyy="0.03266666666666666" iyz="0" izz="0.03266666666666666"/>
    </inertial>
  </link>
  <joint name="platform_joint" type="revolute">
    <parent link="link1"/>
    <child link="anchor1"/>
    <origin xyz="0.7 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="anchor1"/>
  <joint name="platform_fixed" type="fixed">
    <parent link="anchor1"/>
    <child link="platform"/>
    <origin xyz="0.07 0.07 0" rpy="0 0 0.0"/>
  </joint>
  <link name="platform">
    <inertial>
      <origin xyz="0.0 0.0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <joint name="axis2" type="prismatic">
    <parent link="base"/>
    <child link="carriage2"/>
    <origin xyz="0.5 -3.061616997868383e-17 0" rpy="0 0 1.5707963267948966"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="carriage2">
    <inertial>
      <origin xyz="0.0 0.0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="hinge2" type="revolute">
    <parent link="carriage2"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.35 0.0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.03266666666666666" ixy="0" ixz="0" iyy="0.03266666666666666" iyz="0" izz="0.03266666666666666"/>
    </inertial>
  </link>
  <joint name="tip2_fixed" type="fixed">
    <parent link="link2"/>
    <child link="tip2"/>
    <origin xyz="0.7 0.0 0" rpy="0 0 0.0"/>
  </joint>
  <link name="tip2"/>
  <joint name="anchor2_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor2"/>
    <origin xyz="0.07 -0.07 0" rpy="0 0 0.0"/>
  </joint>
  <link name="anchor2"/>
  <joint name="axis3" type="prismatic">
    <parent link="base"/>
    <child link="carriage3"/>
    <origin xyz="6.123233995736766e-17 0.5 0" rpy="0 0 3.141592653589793"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="carriage3">
    <inertial>
      <origin xyz="0.0 0.0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="hinge3" type="revolute">
    <parent link="carriage3"/>
    <child link="link3"/>
    <origin xyz="0.0 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.35 0.0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.03266666666666666" ixy="0" ixz="0" iyy="0.03266666666666666" iyz="0" izz="0.03266666666666666"/>
    </inertial>
  </link>
  <joint name="tip3_fixed" type="fixed">
    <parent link="link3"/>
    <child link="tip3"/>
    <origin xyz="0.7 0.0 0" rpy="0 0 0.0"/>
  </joint>
  <link name="tip3"/>
  <joint name="anchor3_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor3"/>
    <origin xyz="0.07000000000000002 0.06999999999999999 0" rpy="0 0 0.0"/>
  </joint>
  <link name="anchor3"/>
  <joint name="axis4" type="prismatic">
    <parent link="base"/>
    <child link="carriage4"/>
    <origin xyz="-0.5 9.184850993605148e-17 0" rpy="0 0 4.71238898038469"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="carriage4">
    <inertial>
      <origin xyz="0.0 0.0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="hinge4" type="revolute">
    <parent link="carriage4"/>
    <child link="link4"/>
    <origin xyz="0.0 0.0 0" rpy="0 0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.35 0.0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.03266666666666666" ixy="0" ixz="0" iyy="0.03266666666666666" iyz="0" izz="0.03266666666666666"/>
    </inertial>
  </link>
  <joint name="tip4_fixed" type="fixed">
    <parent link="link4"/>
    <child link="tip4"/>
    <origin xyz="0.7 0.0 0" rpy="0 0 0.0"/>
  </joint>
  <link name="tip4"/>
  <joint name="anchor4_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor4"/>
    <origin xyz="-0.06999999999999999 0.07000000000000002 0" rpy="0 0 0.0"/>
  </joint>
  <link name="anchor4"/>
</robot>
