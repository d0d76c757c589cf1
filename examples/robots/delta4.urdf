<?xml version="1.0"?>
<!-- A Delta robot with four parallelogram arms (m = 3: x, y, z; n = 4 revolute drives; r = 1). Written by generate_delta.py. -->
<robot name="delta4">
  <link name="base"/>
  <link name="upper1">
    <inertial>
      <origin xyz="0.14332776233491 0.0 -0.044239716817218" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000254125908964" ixy="0.0" ixz="0.000655589643737" iyy="0.002341208333333" iyz="0.0" izz="0.002175749091036"/>
    </inertial>
  </link>
  <joint name="drive1" type="revolute">
    <parent link="base"/>
    <child link="upper1"/>
    <origin xyz="0.2 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="cross1a">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="rod1a_u1" type="revolute">
    <parent link="upper1"/>
    <child link="cross1a"/>
    <origin xyz="0.238879603891516 0.04 -0.073732861362031" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="rod1a">
    <inertial>
      <origin xyz="-0.189439801945758 0.0 -0.163133569318985" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.000444251080204" ixy="0.0" ixz="-0.000514844008973" iyy="0.001042116666667" iyz="0.0" izz="0.000598765586463"/>
    </inertial>
  </link>
  <joint name="rod1a_u2" type="revolute">
    <parent link="cross1a"/>
    <child link="rod1a"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.652534277275939 0.0 -0.757759207783032"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="hinge1">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="platform_r1" type="revolute">
    <parent link="rod1a"/>
    <child link="hinge1"/>
    <origin xyz="-0.378879603891516 0.0 -0.326267138637969" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="hinge2">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="platform_r2" type="revolute">
    <parent link="hinge1"/>
    <child link="hinge2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="hinge3">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="platform_r3" type="revolute">
    <parent link="hinge2"/>
    <child link="hinge3"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="platform">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0008" ixy="0.0" ixz="0.0" iyy="0.0008" iyz="0.0" izz="0.0016"/>
    </inertial>
  </link>
  <joint name="platform_fixed" type="fixed">
    <parent link="hinge3"/>
    <child link="platform"/>
    <origin xyz="-0.06 -0.04 0.0" rpy="0 0 0"/>
  </joint>
  <link name="cross1b">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="rod1b_u1" type="revolute">
    <parent link="upper1"/>
    <child link="cross1b"/>
    <origin xyz="0.238879603891516 -0.04 -0.073732861362031" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="rod1b">
    <inertial>
      <origin xyz="-0.189439801945758 0.0 -0.163133569318985" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.000444251080204" ixy="0.0" ixz="-0.000514844008973" iyy="0.001042116666667" iyz="0.0" izz="0.000598765586463"/>
    </inertial>
  </link>
  <joint name="rod1b_u2" type="revolute">
    <parent link="cross1b"/>
    <child link="rod1b"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.652534277275939 0.0 -0.757759207783032"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="upper2">
    <inertial>
      <origin xyz="0.0 0.14332776233491 -0.044239716817218" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.002341208333333" ixy="0.0" ixz="0.0" iyy="0.000254125908964" iyz="0.000655589643737" izz="0.002175749091036"/>
    </inertial>
  </link>
  <joint name="drive2" type="revolute">
    <parent link="base"/>
    <child link="upper2"/>
    <origin xyz="0.0 0.2 0.0" rpy="0 0 0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="cross2a">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="rod2a_u1" type="revolute">
    <parent link="upper2"/>
    <child link="cross2a"/>
    <origin xyz="-0.04 0.238879603891516 -0.073732861362031" rpy="0 0 0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="rod2a">
    <inertial>
      <origin xyz="0.0 -0.189439801945758 -0.163133569318985" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.001042116666667" ixy="0.0" ixz="0.0" iyy="0.000444251080204" iyz="-0.000514844008973" izz="0.000598765586463"/>
    </inertial>
  </link>
  <joint name="rod2a_u2" type="revolute">
    <parent link="cross2a"/>
    <child link="rod2a"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.652534277275939 -0.757759207783032"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="cross2b">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="rod2b_u1" type="revolute">
    <parent link="upper2"/>
    <child link="cross2b"/>
    <origin xyz="0.04 0.238879603891516 -0.073732861362031" rpy="0 0 0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="rod2b">
    <inertial>
      <origin xyz="0.0 -0.189439801945758 -0.163133569318985" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.001042116666667" ixy="0.0" ixz="0.0" iyy="0.000444251080204" iyz="-0.000514844008973" izz="0.000598765586463"/>
    </inertial>
  </link>
  <joint name="rod2b_u2" type="revolute">
    <parent link="cross2b"/>
    <child link="rod2b"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.652534277275939 -0.757759207783032"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="upper3">
    <inertial>
      <origin xyz="-0.14332776233491 0.0 -0.044239716817218" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000254125908964" ixy="0.0" ixz="-0.000655589643737" iyy="0.002341208333333" iyz="0.0" izz="0.002175749091036"/>
    </inertial>
  </link>
  <joint name="drive3" type="revolute">
    <parent link="base"/>
    <child link="upper3"/>
    <origin xyz="-0.2 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="cross3a">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="rod3a_u1" type="revolute">
    <parent link="upper3"/>
    <child link="cross3a"/>
    <origin xyz="-0.238879603891516 -0.04 -0.073732861362031" rpy="0 0 0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="rod3a">
    <inertial>
      <origin xyz="0.189439801945758 0.0 -0.163133569318985" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.000444251080204" ixy="0.0" ixz="0.000514844008973" iyy="0.001042116666667" iyz="0.0" izz="0.000598765586463"/>
    </inertial>
  </link>
  <joint name="rod3a_u2" type="revolute">
    <parent link="cross3a"/>
    <child link="rod3a"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="-0.652534277275939 0.0 -0.757759207783032"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="cross3b">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="rod3b_u1" type="revolute">
    <parent link="upper3"/>
    <child link="cross3b"/>
    <origin xyz="-0.238879603891516 0.04 -0.073732861362031" rpy="0 0 0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="rod3b">
    <inertial>
      <origin xyz="0.189439801945758 0.0 -0.163133569318985" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.000444251080204" ixy="0.0" ixz="0.000514844008973" iyy="0.001042116666667" iyz="0.0" izz="0.000598765586463"/>
    </inertial>
  </link>
  <joint name="rod3b_u2" type="revolute">
    <parent link="cross3b"/>
    <child link="rod3b"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="-0.652534277275939 0.0 -0.757759207783032"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="upper4">
    <inertial>
      <origin xyz="0.0 -0.14332776233491 -0.044239716817218" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.002341208333333" ixy="0.0" ixz="0.0" iyy="0.000254125908964" iyz="-0.000655589643737" izz="0.002175749091036"/>
    </inertial>
  </link>
  <joint name="drive4" type="revolute">
    <parent link="base"/>
    <child link="upper4"/>
    <origin xyz="0.0 -0.2 0.0" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="cross4a">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="rod4a_u1" type="revolute">
    <parent link="upper4"/>
    <child link="cross4a"/>
    <origin xyz="0.04 -0.238879603891516 -0.073732861362031" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="rod4a">
    <inertial>
      <origin xyz="0.0 0.189439801945758 -0.163133569318985" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.001042116666667" ixy="0.0" ixz="0.0" iyy="0.000444251080204" iyz="0.000514844008973" izz="0.000598765586463"/>
    </inertial>
  </link>
  <joint name="rod4a_u2" type="revolute">
    <parent link="cross4a"/>
    <child link="rod4a"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 -0.652534277275939 -0.757759207783032"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="cross4b">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="rod4b_u1" type="revolute">
    <parent link="upper4"/>
    <child link="cross4b"/>
    <origin xyz="-0.04 -0.238879603891516 -0.073732861362031" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="rod4b">
    <inertial>
      <origin xyz="0.0 0.189439801945758 -0.163133569318985" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.001042116666667" ixy="0.0" ixz="0.0" iyy="0.000444251080204" iyz="0.000514844008973" izz="0.000598765586463"/>
    </inertial>
  </link>
  <joint name="rod4b_u2" type="revolute">
    <parent link="cross4b"/>
    <child link="rod4b"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 -0.652534277275939 -0.757759207783032"/>
    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>
  </joint>
  <link name="tip1b"/>
  <joint name="tip1b_fixed" type="fixed">
    <parent link="rod1b"/>
    <child link="tip1b"/>
    <origin xyz="-0.378879603891516 0.0 -0.326267138637969" rpy="0 0 0"/>
  </joint>
  <link name="tip2a"/>
  <joint name="tip2a_fixed" type="fixed">
    <parent link="rod2a"/>
    <child link="tip2a"/>
    <origin xyz="0.0 -0.378879603891516 -0.326267138637969" rpy="0 0 0"/>
  </joint>
  <link name="tip2b"/>
  <joint name="tip2b_fixed" type="fixed">
    <parent link="rod2b"/>
    <child link="tip2b"/>
    <origin xyz="0.0 -0.378879603891516 -0.326267138637969" rpy="0 0 0"/>
  </joint>
  <link name="tip3a"/>
  <joint name="tip3a_fixed" type="fixed">
    <parent link="rod3a"/>
    <child link="tip3a"/>
    <origin xyz="0.378879603891516 0.0 -0.326267138637969" rpy="0 0 0"/>
  </joint>
  <link name="tip3b"/>
  <joint name="tip3b_fixed" type="fixed">
    <parent link="rod3b"/>
    <child link="tip3b"/>
    <origin xyz="0.378879603891516 0.0 -0.326267138637969" rpy="0 0 0"/>
  </joint>
  <link name="tip4a"/>
  <joint name="tip4a_fixed" type="fixed">
    <parent link="rod4a"/>
    <child link="tip4a"/>
    <origin xyz="0.0 0.378879603891516 -0.326267138637969" rpy="0 0 0"/>
  </joint>
  <link name="tip4b"/>
  <joint name="tip4b_fixed" type="fixed">
    <parent link="rod4b"/>
    <child link="tip4b"/>
    <origin xyz="0.0 0.378879603891516 -0.326267138637969" rpy="0 0 0"/>
  </joint>
  <link name="anchor1b"/>
  <joint name="anchor1b_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor1b"/>
    <origin xyz="0.06 -0.04 0.0" rpy="0 0 0"/>
  </joint>
  <link name="anchor2a"/>
  <joint name="anchor2a_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor2a"/>
    <origin xyz="-0.04 0.06 0.0" rpy="0 0 0"/>
  </joint>
  <link name="anchor2b"/>
  <joint name="anchor2b_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor2b"/>
    <origin xyz="0.04 0.06 0.0" rpy="0 0 0"/>
  </joint>
  <link name="anchor3a"/>
  <joint name="anchor3a_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor3a"/>
    <origin xyz="-0.06 -0.04 0.0" rpy="0 0 0"/>
  </joint>
  <link name="anchor3b"/>
  <joint name="anchor3b_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor3b"/>
    <origin xyz="-0.06 0.04 0.0" rpy="0 0 0"/>
  </joint>
  <link name="anchor4a"/>
  <joint name="anchor4a_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor4a"/>
    <origin xyz="0.04 -0.06 0.0" rpy="0 0 0"/>
  </joint>
  <link name="anchor4b"/>
  <joint name="anchor4b_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor4b"/>
    <origin xyz="-0.04 -0.06 0.0" rpy="0 0 0"/>
  </joint>
</robot>
