<?xml version="1.0"?>
<!-- A Delta robot with four parallelogram arms (m = 3: x, y, z; n = 4 revolute drives; r = 1). Written by generate_delta.py. -->
<mujoco model="delta4">
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="base" pos="0.0 0.0 0.0">
      <body name="upper1" pos="0.2 0.0 0.0">
        <joint name="drive1" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0" limited="false"/>
        <inertial pos="0.14332776233491 0.0 -0.044239716817218" mass="0.35" fullinertia="0.000254125908964 0.002341208333333 0.002175749091036 0.0 0.000655589643737 0.0"/>
        <body name="cross1a" pos="0.238879603891516 0.04 -0.073732861362031">
          <joint name="rod1a_u1" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0" limited="false"/>
          <inertial pos="0.0 0.0 0.0" mass="0.01" fullinertia="1e-06 1e-06 1e-06 0.0 0.0 0.0"/>
          <body name="rod1a" pos="0.0 0.0 0.0">
            <joint name="rod1a_u2" type="hinge" pos="0 0 0" axis="0.652534277275939 0.0 -0.757759207783032" limited="false"/>
            <inertial pos="-0.189439801945758 0.0 -0.163133569318985" mass="0.05" fullinertia="0.000444251080204 0.001042116666667 0.000598765586463 0.0 -0.000514844008973 0.0"/>
            <body name="hinge1" pos="-0.378879603891516 0.0 -0.326267138637969">
              <joint name="platform_r1" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0" limited="false"/>
              <inertial pos="0.0 0.0 0.0" mass="0.01" fullinertia="1e-06 1e-06 1e-06 0.0 0.0 0.0"/>
              <body name="hinge2" pos="0.0 0.0 0.0">
                <joint name="platform_r2" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0" limited="false"/>
                <inertial pos="0.0 0.0 0.0" mass="0.01" fullinertia="1e-06 1e-06 1e-06 0.0 0.0 0.0"/>
                <body name="hinge3" pos="0.0 0.0 0.0">
                  <joint name="platform_r3" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0" limited="false"/>
                  <inertial pos="0.0 0.0 0.0" mass="0.01" fullinertia="1e-06 1e-06 1e-06 0.0 0.0 0.0"/>
                  <body name="platform" pos="-0.06 -0.04 0.0">
                    <inertial pos="0.0 0.0 0.0" mass="0.5" fullinertia="0.0008 0.0008 0.0016 0.0 0.0 0.0"/>
                    <site name="anchor1b" pos="0.06 -0.04 0.0"/>
                    <site name="anchor2a" pos="-0.04 0.06 0.0"/>
                    <site name="anchor2b" pos="0.04 0.06 0.0"/>
                    <site name="anchor3a" pos="-0.06 -0.04 0.0"/>
                    <site name="anchor3b" pos="-0.06 0.04 0.0"/>
                    <site name="anchor4a" pos="0.04 -0.06 0.0"/>
                    <site name="anchor4b" pos="-0.04 -0.06 0.0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
        <body name="cross1b" pos="0.238879603891516 -0.04 -0.073732861362031">
          <joint name="rod1b_u1" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0" limited="false"/>
          <inertial pos="0.0 0.0 0.0" mass="0.01" fullinertia="1e-06 1e-06 1e-06 0.0 0.0 0.0"/>
          <body name="rod1b" pos="0.0 0.0 0.0">
            <joint name="rod1b_u2" type="hinge" pos="0 0 0" axis="0.652534277275939 0.0 -0.757759207783032" limited="false"/>
            <inertial pos="-0.189439801945758 0.0 -0.163133569318985" mass="0.05" fullinertia="0.000444251080204 0.001042116666667 0.000598765586463 0.0 -0.000514844008973 0.0"/>
            <site name="tip1b" pos="-0.378879603891516 0.0 -0.326267138637969"/>
          </body>
        </body>
      </body>
      <body name="upper2" pos="0.0 0.2 0.0">
        <joint name="drive2" type="hinge" pos="0 0 0" axis="-1.0 0.0 0.0" limited="false"/>
        <inertial pos="0.0 0.14332776233491 -0.044239716817218" mass="0.35" fullinertia="0.002341208333333 0.000254125908964 0.002175749091036 0.0 0.0 0.000655589643737"/>
        <body name="cross2a" pos="-0.04 0.238879603891516 -0.073732861362031">
          <joint name="rod2a_u1" type="hinge" pos="0 0 0" axis="-1.0 0.0 0.0" limited="false"/>
          <inertial pos="0.0 0.0 0.0" mass="0.01" fullinertia="1e-06 1e-06 1e-06 0.0 0.0 0.0"/>
          <body name="rod2a" pos="0.0 0.0 0.0">
            <joint name="rod2a_u2" type="hinge" pos="0 0 0" axis="0.0 0.652534277275939 -0.757759207783032" limited="false"/>
            <inertial pos="0.0 -0.189439801945758 -0.163133569318985" mass="0.05" fullinertia="0.001042116666667 0.000444251080204 0.000598765586463 0.0 0.0 -0.000514844008973"/>
            <site name="tip2a" pos="0.0 -0.378879603891516 -0.326267138637969"/>
          </body>
        </body>
        <body name="cross2b" pos="0.04 0.238879603891516 -0.073732861362031">
          <joint name="rod2b_u1" type="hinge" pos="0 0 0" axis="-1.0 0.0 0.0" limited="false"/>
          <inertial pos="0.0 0.0 0.0" mass="0.01" fullinertia="1e-06 1e-06 1e-06 0.0 0.0 0.0"/>
          <body name="rod2b" pos="0.0 0.0 0.0">
            <joint name="rod2b_u2" type="hinge" pos="0 0 0" axis="0.0 0.652534277275939 -0.757759207783032" limited="false"/>
            <inertial pos="0.0 -0.189439801945758 -0.163133569318985" mass="0.05" fullinertia="0.001042116666667 0.000444251080204 0.000598765586463 0.0 0.0 -0.000514844008973"/>
            <site name="tip2b" pos="0.0 -0.378879603891516 -0.326267138637969"/>
          </body>
        </body>
      </body>
      <body name="upper3" pos="-0.2 0.0 0.0">
        <joint name="drive3" type="hinge" pos="0 0 0" axis="0.0 -1.0 0.0" limited="false"/>
        <inertial pos="-0.14332776233491 0.0 -0.044239716817218" mass="0.35" fullinertia="0.000254125908964 0.002341208333333 0.002175749091036 0.0 -0.000655589643737 0.0"/>
        <body name="cross3a" pos="-0.238879603891516 -0.04 -0.073732861362031">
          <joint name="rod3a_u1" type="hinge" pos="0 0 0" axis="0.0 -1.0 0.0" limited="false"/>
          <inertial pos="0.0 0.0 0.0" mass="0.01" fullinertia="1e-06 1e-06 1e-06 0.0 0.0 0.0"/>
          <body name="rod3a" pos="0.0 0.0 0.0">
            <joint name="rod3a_u2" type="hinge" pos="0 0 0" axis="-0.652534277275939 0.0 -0.757759207783032" limited="false"/>
            <inertial pos="0.189439801945758 0.0 -0.163133569318985" mass="0.05" fullinertia="0.000444251080204 0.001042116666667 0.000598765586463 0.0 0.000514844008973 0.0"/>
            <site name="tip3a" pos="0.378879603891516 0.0 -0.326267138637969"/>
          </body>
        </body>
        <body name="cross3b" pos="-0.238879603891516 0.04 -0.073732861362031">
          <joint name="rod3b_u1" type="hinge" pos="0 0 0" axis="0.0 -1.0 0.0" limited="false"/>
          <inertial pos="0.0 0.0 0.0" mass="0.01" fullinertia="1e-06 1e-06 1e-06 0.0 0.0 0.0"/>
          <body name="rod3b" pos="0.0 0.0 0.0">
            <joint name="rod3b_u2" type="hinge" pos="0 0 0" axis="-0.652534277275939 0.0 -0.757759207783032" limited="false"/>
            <inertial pos="0.189439801945758 0.0 -0.163133569318985" mass="0.05" fullinertia="0.000444251080204 0.001042116666667 0.000598765586463 0.0 0.000514844008973 0.0"/>
            <site name="tip3b" pos="0.378879603891516 0.0 -0.326267138637969"/>
          </body>
        </body>
      </body>
      <body name="upper4" pos="0.0 -0.2 0.0">
        <joint name="drive4" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0" limited="false"/>
        <inertial pos="0.0 -0.14332776233491 -0.044239716817218" mass="0.35" fullinertia="0.002341208333333 0.000254125908964 0.002175749091036 0.0 0.0 -0.000655589643737"/>
        <body name="cross4a" pos="0.04 -0.238879603891516 -0.073732861362031">
          <joint name="rod4a_u1" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0" limited="false"/>
          <inertial pos="0.0 0.0 0.0" mass="0.01" fullinertia="1e-06 1e-06 1e-06 0.0 0.0 0.0"/>
          <body name="rod4a" pos="0.0 0.0 0.0">
            <joint name="rod4a_u2" type="hinge" pos="0 0 0" axis="0.0 -0.652534277275939 -0.757759207783032" limited="false"/>
            <inertial pos="0.0 0.189439801945758 -0.163133569318985" mass="0.05" fullinertia="0.001042116666667 0.000444251080204 0.000598765586463 0.0 0.0 0.000514844008973"/>
            <site name="tip4a" pos="0.0 0.378879603891516 -0.326267138637969"/>
          </body>
        </body>
        <body name="cross4b" pos="-0.04 -0.238879603891516 -0.073732861362031">
          <joint name="rod4b_u1" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0" limited="false"/>
          <inertial pos="0.0 0.0 0.0" mass="0.01" fullinertia="1e-06 1e-06 1e-06 0.0 0.0 0.0"/>
          <body name="rod4b" pos="0.0 0.0 0.0">
            <joint name="rod4b_u2" type="hinge" pos="0 0 0" axis="0.0 -0.652534277275939 -0.757759207783032" limited="false"/>
            <inertial pos="0.0 0.189439801945758 -0.163133569318985" mass="0.05" fullinertia="0.001042116666667 0.000444251080204 0.000598765586463 0.0 0.0 0.000514844008973"/>
            <site name="tip4b" pos="0.0 0.378879603891516 -0.326267138637969"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="loop_1b" site1="tip1b" site2="anchor1b"/>
    <connect name="loop_2a" site1="tip2a" site2="anchor2a"/>
    <connect name="loop_2b" site1="tip2b" site2="anchor2b"/>
    <connect name="loop_3a" site1="tip3a" site2="anchor3a"/>
    <connect name="loop_3b" site1="tip3b" site2="anchor3b"/>
    <connect name="loop_4a" site1="tip4a" site2="anchor4a"/>
    <connect name="loop_4b" site1="tip4b" site2="anchor4b"/>
  </equality>
</mujoco>
