<?xml version="1.0"?>
<!-- An eight-leg Stewart-Gough platform: eight UPS legs with prismatic drives (drive1..drive8); leg 1 carries the platform, legs 2-8 close at the anchors. Written by generate_stewart.py. -->
<robot name="stewart8">
  <link name="base"/>
  <joint name="ux1" type="revolute">
    <parent link="base"/>
    <child link="cross1"/>
    <origin xyz="0.5 0.0 0.0" rpy="-0.199976535680915 -0.330543253019915 0.0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cross1">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="uy1" type="revolute">
    <parent link="cross1"/>
    <child link="cylinder1"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cylinder1">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.020459375" ixy="0" ixz="0" iyy="0.020459375" iyz="0" izz="0.00091875"/>
    </inertial>
  </link>
  <joint name="drive1" type="prismatic">
    <parent link="cylinder1"/>
    <child link="rod1"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="rod1">
    <inertial>
      <origin xyz="0.0 0.0 -0.25" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.020889583333333" ixy="0" ixz="0" iyy="0.020889583333333" iyz="0" izz="0.0001125"/>
    </inertial>
  </link>
  <joint name="sx1" type="revolute">
    <parent link="rod1"/>
    <child link="ball1a"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="ball1a"/>
  <joint name="sy1" type="revolute">
    <parent link="ball1a"/>
    <child link="ball1b"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="ball1b"/>
  <joint name="sz1" type="revolute">
    <parent link="ball1b"/>
    <child link="anchor1"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="anchor1"/>
  <joint name="platform_fixed" type="fixed">
    <parent link="anchor1"/>
    <child link="platform"/>
    <origin xyz="-0.245743238652445 -0.163761013889301 0.052844971251346" rpy="0.211093333222746 0.323713008872905 0.068056640109311"/>
  </joint>
  <link name="platform">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.1806" ixy="0" ixz="0" iyy="0.1806" iyz="0" izz="0.36"/>
    </inertial>
  </link>
  <joint name="ux2" type="revolute">
    <parent link="base"/>
    <child link="cross2"/>
    <origin xyz="0.318198051533946 0.318198051533946 0.04" rpy="0.377074958747887 -0.106040955371992 0.0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cross2">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="uy2" type="revolute">
    <parent link="cross2"/>
    <child link="cylinder2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cylinder2">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.020459375" ixy="0" ixz="0" iyy="0.020459375" iyz="0" izz="0.00091875"/>
    </inertial>
  </link>
  <joint name="drive2" type="prismatic">
    <parent link="cylinder2"/>
    <child link="rod2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="rod2">
    <inertial>
      <origin xyz="0.0 0.0 -0.25" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.020889583333333" ixy="0" ixz="0" iyy="0.020889583333333" iyz="0" izz="0.0001125"/>
    </inertial>
  </link>
  <joint name="tip2_fixed" type="fixed">
    <parent link="rod2"/>
    <child link="tip2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="tip2"/>
  <joint name="anchor2_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor2"/>
    <origin xyz="0.251140714835158 0.067292951726655 -0.03" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="anchor2"/>
  <joint name="ux3" type="revolute">
    <parent link="base"/>
    <child link="cross3"/>
    <origin xyz="0.0 0.5 0.0" rpy="0.323713008872905 -0.211093333222747 0.0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cross3">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="uy3" type="revolute">
    <parent link="cross3"/>
    <child link="cylinder3"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cylinder3">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.020459375" ixy="0" ixz="0" iyy="0.020459375" iyz="0" izz="0.00091875"/>
    </inertial>
  </link>
  <joint name="drive3" type="prismatic">
    <parent link="cylinder3"/>
    <child link="rod3"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="rod3">
    <inertial>
      <origin xyz="0.0 0.0 -0.25" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.020889583333333" ixy="0" ixz="0" iyy="0.020889583333333" iyz="0" izz="0.0001125"/>
    </inertial>
  </link>
  <joint name="tip3_fixed" type="fixed">
    <parent link="rod3"/>
    <child link="tip3"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="tip3"/>
  <joint name="anchor3_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor3"/>
    <origin xyz="-0.15 0.259807621135332 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="anchor3"/>
  <joint name="ux4" type="revolute">
    <parent link="base"/>
    <child link="cross4"/>
    <origin xyz="-0.318198051533946 0.318198051533946 0.04" rpy="0.098565967880003 0.379007258438818 0.0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cross4">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="uy4" type="revolute">
    <parent link="cross4"/>
    <child link="cylinder4"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cylinder4">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.020459375" ixy="0" ixz="0" iyy="0.020459375" iyz="0" izz="0.00091875"/>
    </inertial>
  </link>
  <joint name="drive4" type="prismatic">
    <parent link="cylinder4"/>
    <child link="rod4"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="rod4">
    <inertial>
      <origin xyz="0.0 0.0 -0.25" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.020889583333333" ixy="0" ixz="0" iyy="0.020889583333333" iyz="0" izz="0.0001125"/>
    </inertial>
  </link>
  <joint name="tip4_fixed" type="fixed">
    <parent link="rod4"/>
    <child link="tip4"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="tip4"/>
  <joint name="anchor4_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor4"/>
    <origin xyz="-0.067292951726655 0.251140714835158 -0.03" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="anchor4"/>
  <joint name="ux5" type="revolute">
    <parent link="base"/>
    <child link="cross5"/>
    <origin xyz="-0.5 0.0 0.0" rpy="0.199976535680915 0.330543253019915 0.0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cross5">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="uy5" type="revolute">
    <parent link="cross5"/>
    <child link="cylinder5"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cylinder5">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.020459375" ixy="0" ixz="0" iyy="0.020459375" iyz="0" izz="0.00091875"/>
    </inertial>
  </link>
  <joint name="drive5" type="prismatic">
    <parent link="cylinder5"/>
    <child link="rod5"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="rod5">
    <inertial>
      <origin xyz="0.0 0.0 -0.25" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.020889583333333" ixy="0" ixz="0" iyy="0.020889583333333" iyz="0" izz="0.0001125"/>
    </inertial>
  </link>
  <joint name="tip5_fixed" type="fixed">
    <parent link="rod5"/>
    <child link="tip5"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="tip5"/>
  <joint name="anchor5_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor5"/>
    <origin xyz="-0.259807621135332 -0.15 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="anchor5"/>
  <joint name="ux6" type="revolute">
    <parent link="base"/>
    <child link="cross6"/>
    <origin xyz="-0.318198051533946 -0.318198051533946 0.04" rpy="-0.377074958747887 0.106040955371992 0.0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cross6">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="uy6" type="revolute">
    <parent link="cross6"/>
    <child link="cylinder6"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cylinder6">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.020459375" ixy="0" ixz="0" iyy="0.020459375" iyz="0" izz="0.00091875"/>
    </inertial>
  </link>
  <joint name="drive6" type="prismatic">
    <parent link="cylinder6"/>
    <child link="rod6"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="rod6">
    <inertial>
      <origin xyz="0.0 0.0 -0.25" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.020889583333333" ixy="0" ixz="0" iyy="0.020889583333333" iyz="0" izz="0.0001125"/>
    </inertial>
  </link>
  <joint name="tip6_fixed" type="fixed">
    <parent link="rod6"/>
    <child link="tip6"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="tip6"/>
  <joint name="anchor6_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor6"/>
    <origin xyz="-0.251140714835158 -0.067292951726655 -0.03" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="anchor6"/>
  <joint name="ux7" type="revolute">
    <parent link="base"/>
    <child link="cross7"/>
    <origin xyz="0.0 -0.5 0.0" rpy="-0.323713008872905 0.211093333222747 0.0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cross7">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="uy7" type="revolute">
    <parent link="cross7"/>
    <child link="cylinder7"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cylinder7">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.020459375" ixy="0" ixz="0" iyy="0.020459375" iyz="0" izz="0.00091875"/>
    </inertial>
  </link>
  <joint name="drive7" type="prismatic">
    <parent link="cylinder7"/>
    <child link="rod7"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="rod7">
    <inertial>
      <origin xyz="0.0 0.0 -0.25" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.020889583333333" ixy="0" ixz="0" iyy="0.020889583333333" iyz="0" izz="0.0001125"/>
    </inertial>
  </link>
  <joint name="tip7_fixed" type="fixed">
    <parent link="rod7"/>
    <child link="tip7"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="tip7"/>
  <joint name="anchor7_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor7"/>
    <origin xyz="0.15 -0.259807621135332 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="anchor7"/>
  <joint name="ux8" type="revolute">
    <parent link="base"/>
    <child link="cross8"/>
    <origin xyz="0.318198051533946 -0.318198051533946 0.04" rpy="-0.098565967880003 -0.379007258438818 0.0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cross8">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="uy8" type="revolute">
    <parent link="cross8"/>
    <child link="cylinder8"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="cylinder8">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.020459375" ixy="0" ixz="0" iyy="0.020459375" iyz="0" izz="0.00091875"/>
    </inertial>
  </link>
  <joint name="drive8" type="prismatic">
    <parent link="cylinder8"/>
    <child link="rod8"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="rod8">
    <inertial>
      <origin xyz="0.0 0.0 -0.25" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.020889583333333" ixy="0" ixz="0" iyy="0.020889583333333" iyz="0" izz="0.0001125"/>
    </inertial>
  </link>
  <joint name="tip8_fixed" type="fixed">
    <parent link="rod8"/>
    <child link="tip8"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="tip8"/>
  <joint name="anchor8_fixed" type="fixed">
    <parent link="platform"/>
    <child link="anchor8"/>
    <origin xyz="0.067292951726655 -0.251140714835158 -0.03" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="anchor8"/>
</robot>
