<mujoco model="calibration_stand">
  <compiler angle="radian"/>

  <option timestep="0.0005">
    <flag contact="disable"/>
  </option>

  <statistic extent="0.4" center="0 0 0.12"/>

  <worldbody>
    <geom name="bench" size="0.15 0.1 0.01" pos="0 0 -0.01" type="box" rgba="0.35 0.3 0.25 1"/>
    <geom name="housing" size="0.025 0.04" pos="0 0 0.04" type="cylinder" rgba="0.15 0.15 0.18 1"/>
    <geom name="frame_post_l" size="0.008 0.03 0.11" pos="-0.08 0 0.11" type="box" rgba="0.55 0.57 0.6 1"/>
    <geom name="frame_post_r" size="0.008 0.03 0.11" pos="0.08 0 0.11" type="box" rgba="0.55 0.57 0.6 1"/>
    <geom name="frame_beam" size="0.088 0.03 0.008" pos="0 0 0.228" type="box" rgba="0.55 0.57 0.6 1"/>
    <geom name="load_cell_body" size="0.016 0.01" pos="0 0 0.21" type="cylinder" rgba="0.2 0.45 0.75 1"/>
    <light pos="0 -0.4 0.6" dir="0 0.514496 -0.857493"/>
    <body name="armature" pos="0 0 0.11">
      <joint name="armature" type="slide" damping="2"/>
      <geom name="armature" size="0.012 0.03" pos="0 0 -0.03" type="cylinder" rgba="0.75 0.45 0.1 1" mass="0.09"/>
      <geom name="push_rod" size="0.003 0.04" pos="0 0 0.04" type="cylinder" rgba="0.85 0.85 0.2 1" mass="0.005"/>
      <body name="load_cell" pos="0 0 0.09">
        <geom name="load_cell_button" size="0.008 0.005" pos="0 0 0.005" type="cylinder" rgba="0.2 0.45 0.75 1" mass="0.01"/>
        <site name="load_cell" size="0.004"/>
      </body>
    </body>
  </worldbody>

  <equality>
    <connect name="load_cell" body1="load_cell" body2="world" anchor="0 0 0" solref="0.001" solimp="0.99 0.999"/>
  </equality>

  <actuator>
    <general name="coil" joint="armature" ctrllimited="false"/>
  </actuator>

  <sensor>
    <force site="load_cell" name="load_cell"/>
    <jointpos joint="armature" name="encoder"/>
  </sensor>
</mujoco>
