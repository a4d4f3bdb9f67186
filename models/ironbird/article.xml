<mujoco model="ironbird_nominal">
  <compiler angle="radian" meshdir="assets"/>

  <option timestep="0.00025" integrator="implicitfast">
    <flag contact="disable"/>
  </option>

  <size nkey="1"/>

  <statistic extent="1.6" center="0 0 1.2"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <asset>
    <mesh name="fuselage_centre" content_type="model/stl" file="fuselage_centre.stl" inertia="exact"/>
    <mesh name="leg_fwd_left" content_type="model/stl" file="leg_fwd_left.stl" inertia="exact"/>
    <mesh name="leg_fwd_right" content_type="model/stl" file="leg_fwd_right.stl" inertia="exact"/>
    <mesh name="leg_aft_left" content_type="model/stl" file="leg_aft_left.stl" inertia="exact"/>
    <mesh name="leg_aft_right" content_type="model/stl" file="leg_aft_right.stl" inertia="exact"/>
    <mesh name="fuselage_fwd_1" content_type="model/stl" file="fuselage_fwd_1.stl" inertia="exact"/>
    <mesh name="fuselage_fwd_2" content_type="model/stl" file="fuselage_fwd_2.stl" inertia="exact"/>
    <mesh name="fuselage_aft_1" content_type="model/stl" file="fuselage_aft_1.stl" inertia="exact"/>
    <mesh name="fuselage_aft_2" content_type="model/stl" file="fuselage_aft_2.stl" inertia="exact"/>
    <mesh name="stabiliser" content_type="model/stl" file="stabiliser.stl" inertia="exact"/>
    <mesh name="fin" content_type="model/stl" file="fin.stl" inertia="exact"/>
    <mesh name="wing_left_1" content_type="model/stl" file="wing_left_1.stl" inertia="exact"/>
    <mesh name="wing_left_1_le_flange" content_type="model/stl" file="wing_left_1_le_flange.stl" inertia="exact"/>
    <mesh name="wing_left_1_te_flange" content_type="model/stl" file="wing_left_1_te_flange.stl" inertia="exact"/>
    <mesh name="wing_left_2" content_type="model/stl" file="wing_left_2.stl" inertia="exact"/>
    <mesh name="wing_left_2_le_flange" content_type="model/stl" file="wing_left_2_le_flange.stl" inertia="exact"/>
    <mesh name="wing_left_2_te_flange" content_type="model/stl" file="wing_left_2_te_flange.stl" inertia="exact"/>
    <mesh name="wing_left_3" content_type="model/stl" file="wing_left_3.stl" inertia="exact"/>
    <mesh name="wing_left_3_le_flange" content_type="model/stl" file="wing_left_3_le_flange.stl" inertia="exact"/>
    <mesh name="wing_left_3_te_flange" content_type="model/stl" file="wing_left_3_te_flange.stl" inertia="exact"/>
    <mesh name="wing_left_4" content_type="model/stl" file="wing_left_4.stl" inertia="exact"/>
    <mesh name="wing_left_4_le_flange" content_type="model/stl" file="wing_left_4_le_flange.stl" inertia="exact"/>
    <mesh name="wing_left_4_te_flange" content_type="model/stl" file="wing_left_4_te_flange.stl" inertia="exact"/>
    <mesh name="wing_left_5" content_type="model/stl" file="wing_left_5.stl" inertia="exact"/>
    <mesh name="wing_left_5_le_flange" content_type="model/stl" file="wing_left_5_le_flange.stl" inertia="exact"/>
    <mesh name="wing_left_5_te_flange" content_type="model/stl" file="wing_left_5_te_flange.stl" inertia="exact"/>
    <mesh name="wing_left_6" content_type="model/stl" file="wing_left_6.stl" inertia="exact"/>
    <mesh name="wing_left_6_le_flange" content_type="model/stl" file="wing_left_6_le_flange.stl" inertia="exact"/>
    <mesh name="wing_left_6_te_flange" content_type="model/stl" file="wing_left_6_te_flange.stl" inertia="exact"/>
    <mesh name="wing_left_7" content_type="model/stl" file="wing_left_7.stl" inertia="exact"/>
    <mesh name="wing_left_7_le_flange" content_type="model/stl" file="wing_left_7_le_flange.stl" inertia="exact"/>
    <mesh name="wing_left_7_te_flange" content_type="model/stl" file="wing_left_7_te_flange.stl" inertia="exact"/>
    <mesh name="wing_left_8" content_type="model/stl" file="wing_left_8.stl" inertia="exact"/>
    <mesh name="wing_left_8_le_flange" content_type="model/stl" file="wing_left_8_le_flange.stl" inertia="exact"/>
    <mesh name="wing_left_8_te_flange" content_type="model/stl" file="wing_left_8_te_flange.stl" inertia="exact"/>
    <mesh name="wing_left_9" content_type="model/stl" file="wing_left_9.stl" inertia="exact"/>
    <mesh name="wing_left_9_le_flange" content_type="model/stl" file="wing_left_9_le_flange.stl" inertia="exact"/>
    <mesh name="wing_left_9_te_flange" content_type="model/stl" file="wing_left_9_te_flange.stl" inertia="exact"/>
    <mesh name="wing_left_10" content_type="model/stl" file="wing_left_10.stl" inertia="exact"/>
    <mesh name="wing_left_10_le_flange" content_type="model/stl" file="wing_left_10_le_flange.stl" inertia="exact"/>
    <mesh name="wing_left_10_te_flange" content_type="model/stl" file="wing_left_10_te_flange.stl" inertia="exact"/>
    <mesh name="wing_right_1" content_type="model/stl" file="wing_right_1.stl" inertia="exact"/>
    <mesh name="wing_right_1_le_flange" content_type="model/stl" file="wing_right_1_le_flange.stl" inertia="exact"/>
    <mesh name="wing_right_1_te_flange" content_type="model/stl" file="wing_right_1_te_flange.stl" inertia="exact"/>
    <mesh name="wing_right_2" content_type="model/stl" file="wing_right_2.stl" inertia="exact"/>
    <mesh name="wing_right_2_le_flange" content_type="model/stl" file="wing_right_2_le_flange.stl" inertia="exact"/>
    <mesh name="wing_right_2_te_flange" content_type="model/stl" file="wing_right_2_te_flange.stl" inertia="exact"/>
    <mesh name="wing_right_3" content_type="model/stl" file="wing_right_3.stl" inertia="exact"/>
    <mesh name="wing_right_3_le_flange" content_type="model/stl" file="wing_right_3_le_flange.stl" inertia="exact"/>
    <mesh name="wing_right_3_te_flange" content_type="model/stl" file="wing_right_3_te_flange.stl" inertia="exact"/>
    <mesh name="wing_right_4" content_type="model/stl" file="wing_right_4.stl" inertia="exact"/>
    <mesh name="wing_right_4_le_flange" content_type="model/stl" file="wing_right_4_le_flange.stl" inertia="exact"/>
    <mesh name="wing_right_4_te_flange" content_type="model/stl" file="wing_right_4_te_flange.stl" inertia="exact"/>
    <mesh name="wing_right_5" content_type="model/stl" file="wing_right_5.stl" inertia="exact"/>
    <mesh name="wing_right_5_le_flange" content_type="model/stl" file="wing_right_5_le_flange.stl" inertia="exact"/>
    <mesh name="wing_right_5_te_flange" content_type="model/stl" file="wing_right_5_te_flange.stl" inertia="exact"/>
    <mesh name="wing_right_6" content_type="model/stl" file="wing_right_6.stl" inertia="exact"/>
    <mesh name="wing_right_6_le_flange" content_type="model/stl" file="wing_right_6_le_flange.stl" inertia="exact"/>
    <mesh name="wing_right_6_te_flange" content_type="model/stl" file="wing_right_6_te_flange.stl" inertia="exact"/>
    <mesh name="wing_right_7" content_type="model/stl" file="wing_right_7.stl" inertia="exact"/>
    <mesh name="wing_right_7_le_flange" content_type="model/stl" file="wing_right_7_le_flange.stl" inertia="exact"/>
    <mesh name="wing_right_7_te_flange" content_type="model/stl" file="wing_right_7_te_flange.stl" inertia="exact"/>
    <mesh name="wing_right_8" content_type="model/stl" file="wing_right_8.stl" inertia="exact"/>
    <mesh name="wing_right_8_le_flange" content_type="model/stl" file="wing_right_8_le_flange.stl" inertia="exact"/>
    <mesh name="wing_right_8_te_flange" content_type="model/stl" file="wing_right_8_te_flange.stl" inertia="exact"/>
    <mesh name="wing_right_9" content_type="model/stl" file="wing_right_9.stl" inertia="exact"/>
    <mesh name="wing_right_9_le_flange" content_type="model/stl" file="wing_right_9_le_flange.stl" inertia="exact"/>
    <mesh name="wing_right_9_te_flange" content_type="model/stl" file="wing_right_9_te_flange.stl" inertia="exact"/>
    <mesh name="wing_right_10" content_type="model/stl" file="wing_right_10.stl" inertia="exact"/>
    <mesh name="wing_right_10_le_flange" content_type="model/stl" file="wing_right_10_le_flange.stl" inertia="exact"/>
    <mesh name="wing_right_10_te_flange" content_type="model/stl" file="wing_right_10_te_flange.stl" inertia="exact"/>
  </asset>

  <worldbody>
    <site name="anchor_fwd_left" size="0.015" pos="0.18 0.05 2.12447"/>
    <site name="anchor_fwd_right" size="0.015" pos="0.18 -0.05 2.12447"/>
    <site name="anchor_aft_left" size="0.015" pos="-0.18 0.05 2.12447"/>
    <site name="anchor_aft_right" size="0.015" pos="-0.18 -0.05 2.12447"/>
    <body name="fuselage_centre" pos="0 0 1.2">
      <joint name="susp_x" type="slide" axis="1 0 0"/>
      <joint name="susp_y" type="slide" axis="0 1 0"/>
      <joint name="susp_z" type="slide"/>
      <joint name="susp_roll" axis="1 0 0"/>
      <joint name="susp_pitch" axis="0 1 0"/>
      <joint name="susp_yaw"/>
      <geom name="fuselage_centre" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fuselage_centre"/>
      <geom name="centre_ballast_left" size="0.08 0.025 0.0228209" pos="0 0.402862 0" type="box" rgba="0.62 0.64 0.68 1" mass="2.40952"/>
      <geom name="centre_ballast_right" size="0.08 0.025 0.0228209" pos="0 -0.402862 0" type="box" rgba="0.62 0.64 0.68 1" mass="2.40952"/>
      <geom name="leg_fwd_left" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="leg_fwd_left"/>
      <geom name="leg_fwd_right" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="leg_fwd_right"/>
      <geom name="leg_aft_left" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="leg_aft_left"/>
      <geom name="leg_aft_right" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="leg_aft_right"/>
      <site name="leg_fwd_left_foot" size="0.01" pos="0.18 0.05 0.324466"/>
      <site name="leg_fwd_right_foot" size="0.01" pos="0.18 -0.05 0.324466"/>
      <site name="leg_aft_left_foot" size="0.01" pos="-0.18 0.05 0.324466"/>
      <site name="leg_aft_right_foot" size="0.01" pos="-0.18 -0.05 0.324466"/>
      <body name="fuselage_fwd_1" pos="0.4 0 0">
        <joint name="fuselage_fwd_1_bending" stiffness="161504" damping="6.85443" axis="0 1 0"/>
        <joint name="fuselage_fwd_1_torsion" stiffness="12551.3" damping="0.532693" axis="1 0 0"/>
        <geom name="fuselage_fwd_1" pos="-1.66533e-15 0 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fuselage_fwd_1"/>
        <body name="fuselage_fwd_2" pos="0.418629 0 0">
          <joint name="fuselage_fwd_2_bending" stiffness="80751.9" damping="3.42722" axis="0 1 0"/>
          <geom name="fuselage_fwd_2" pos="-1.66533e-15 0 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fuselage_fwd_2"/>
          <geom name="nose_ballast_left" size="0.03 0.02 0.02" pos="0.388629 0.189125 -0.044466" type="box" rgba="0.62 0.64 0.68 1" mass="3.26882"/>
          <geom name="nose_ballast_right" size="0.03 0.02 0.02" pos="0.388629 -0.189125 -0.044466" type="box" rgba="0.62 0.64 0.68 1" mass="3.26882"/>
        </body>
      </body>
      <body name="fuselage_aft_1" pos="-0.4 0 0">
        <joint name="fuselage_aft_1_bending" stiffness="143890" damping="6.10688" axis="0 1 0"/>
        <joint name="fuselage_aft_1_torsion" stiffness="11141.1" damping="0.472841" axis="1 0 0"/>
        <geom name="fuselage_aft_1" pos="1.88738e-15 0 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fuselage_aft_1"/>
        <body name="fuselage_aft_2" pos="-0.471618 0 0">
          <joint name="fuselage_aft_2_bending" stiffness="71945" damping="3.05344" axis="0 1 0"/>
          <geom name="fuselage_aft_2" pos="1.88738e-15 0 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fuselage_aft_2"/>
          <geom name="stabiliser" pos="2.05391e-15 0 1.35308e-16" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="stabiliser"/>
          <geom name="fin" pos="9.99201e-16 0 3.88578e-16" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fin"/>
          <geom name="tail_ballast_left" size="0.03 0.02 0.015" pos="-0.381618 0.159554 -0.041466" type="box" rgba="0.62 0.64 0.68 1" mass="3.15666"/>
          <geom name="tail_ballast_right" size="0.03 0.02 0.015" pos="-0.381618 -0.159554 -0.041466" type="box" rgba="0.62 0.64 0.68 1" mass="3.15666"/>
        </body>
      </body>
      <body name="wing_left_1" pos="0 0.497912 0">
        <joint name="wing_left_1_bending" stiffness="4976.76" damping="0.21122" axis="1 0 0"/>
        <joint name="wing_left_1_torsion" stiffness="6960.55" damping="0.295415" axis="0 1 0"/>
        <geom name="wing_left_1" pos="0 -2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_1"/>
        <geom name="wing_left_1_le_flange" pos="-1.38778e-15 -1.8735e-16 1.12757e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_1_le_flange"/>
        <geom name="wing_left_1_te_flange" pos="1.27676e-15 -1.73472e-16 1.04083e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_1_te_flange"/>
        <body name="wing_left_2" pos="0 0.0704838 0">
          <joint name="wing_left_2_bending" stiffness="2269.94" damping="0.0963391" axis="1 0 0"/>
          <joint name="wing_left_2_torsion" stiffness="3173.31" damping="0.134679" axis="0 1 0"/>
          <geom name="wing_left_2" pos="0 -2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_2"/>
          <geom name="wing_left_2_le_flange" pos="-1.55431e-15 -2.15106e-16 1.30104e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_2_le_flange"/>
          <geom name="wing_left_2_te_flange" pos="1.55431e-15 -2.15106e-16 2.68882e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_2_te_flange"/>
          <body name="wing_left_3" pos="0 0.0704838 0">
            <joint name="wing_left_3_bending" stiffness="2066.15" damping="0.08769" axis="1 0 0"/>
            <joint name="wing_left_3_torsion" stiffness="2886.95" damping="0.122526" axis="0 1 0"/>
            <geom name="wing_left_3" pos="0 -2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_3"/>
            <geom name="wing_left_3_le_flange" pos="-1.41553e-15 -2.01228e-16 1.17094e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_3_le_flange"/>
            <geom name="wing_left_3_te_flange" pos="1.41553e-15 -2.01228e-16 1.17094e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_3_te_flange"/>
            <body name="wing_left_4" pos="0 0.0704838 0">
              <joint name="wing_left_4_bending" stiffness="1876.34" damping="0.0796344" axis="1 0 0"/>
              <joint name="wing_left_4_torsion" stiffness="2620.26" damping="0.111207" axis="0 1 0"/>
              <geom name="wing_left_4" pos="0 -2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_4"/>
              <geom name="wing_left_4_le_flange" pos="-1.41553e-15 -2.01228e-16 1.17094e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_4_le_flange"/>
              <geom name="wing_left_4_te_flange" pos="1.41553e-15 -2.01228e-16 1.17094e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_4_te_flange"/>
              <body name="wing_left_5" pos="0 0.0704838 0">
                <joint name="wing_left_5_bending" stiffness="1699.87" damping="0.0721448" axis="1 0 0"/>
                <joint name="wing_left_5_torsion" stiffness="2372.34" damping="0.100685" axis="0 1 0"/>
                <geom name="wing_left_5" pos="0 -2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_5"/>
                <geom name="wing_left_5_le_flange" pos="-1.38778e-15 -2.01228e-16 1.12757e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_5_le_flange"/>
                <geom name="wing_left_5_te_flange" pos="1.27676e-15 -1.8735e-16 -3.03577e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_5_te_flange"/>
                <body name="wing_left_6" pos="0 0.0704838 0">
                  <joint name="wing_left_6_bending" stiffness="1536.1" damping="0.0651941" axis="1 0 0"/>
                  <joint name="wing_left_6_torsion" stiffness="2142.28" damping="0.0909214" axis="0 1 0"/>
                  <geom name="wing_left_6" pos="0 -2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_6"/>
                  <geom name="wing_left_6_le_flange" pos="-1.44329e-15 -2.15106e-16 3.79471e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_6_le_flange"/>
                  <geom name="wing_left_6_te_flange" pos="1.44329e-15 -2.15106e-16 -1.0842e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_6_te_flange"/>
                  <site name="gust_left_attach" size="0.006" pos="0.117738 0.0352419 -0.00113763"/>
                  <body name="wing_left_7" pos="0 0.0704838 0">
                    <joint name="wing_left_7_bending" stiffness="1384.41" damping="0.0587562" axis="1 0 0"/>
                    <joint name="wing_left_7_torsion" stiffness="1929.23" damping="0.081879" axis="0 1 0"/>
                    <geom name="wing_left_7" pos="0 -2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_7"/>
                    <geom name="wing_left_7_le_flange" pos="-1.52656e-15 -2.35922e-16 1.25767e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_7_le_flange"/>
                    <geom name="wing_left_7_te_flange" pos="1.52656e-15 -2.35922e-16 2.53703e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_7_te_flange"/>
                    <body name="wing_left_8" pos="0 0.0704838 0">
                      <joint name="wing_left_8_bending" stiffness="1244.2" damping="0.0528054" axis="1 0 0"/>
                      <joint name="wing_left_8_torsion" stiffness="1732.32" damping="0.073522" axis="0 1 0"/>
                      <geom name="wing_left_8" pos="0 -2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_8"/>
                      <geom name="wing_left_8_le_flange" pos="-1.41553e-15 -2.15106e-16 -1.34441e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_8_le_flange"/>
                      <geom name="wing_left_8_te_flange" pos="1.41553e-15 -2.15106e-16 2.42861e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_8_te_flange"/>
                      <body name="wing_left_9" pos="0 0.0704838 0">
                        <joint name="wing_left_9_bending" stiffness="1114.87" damping="0.0473167" axis="1 0 0"/>
                        <joint name="wing_left_9_torsion" stiffness="1550.74" damping="0.0658154" axis="0 1 0"/>
                        <geom name="wing_left_9" pos="0 -2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_9"/>
                        <geom name="wing_left_9_le_flange" pos="-1.38778e-15 -2.15106e-16 1.14925e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_9_le_flange"/>
                        <geom name="wing_left_9_te_flange" pos="1.38778e-15 -2.15106e-16 1.14925e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_9_te_flange"/>
                        <site name="aileron_left_attach" size="0.006" pos="-0.157204 0 -0.00105576"/>
                        <body name="wing_left_10" pos="0 0.0704838 0">
                          <joint name="wing_left_10_bending" stiffness="995.861" damping="0.0422657" axis="1 0 0"/>
                          <joint name="wing_left_10_torsion" stiffness="1383.67" damping="0.0587249" axis="0 1 0"/>
                          <geom name="wing_left_10" pos="0 -2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_10"/>
                          <geom name="wing_left_10_le_flange" pos="-1.36002e-15 -2.15106e-16 1.12757e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_10_le_flange"/>
                          <geom name="wing_left_10_te_flange" pos="1.249e-15 -2.01228e-16 1.04083e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_10_te_flange"/>
                          <geom name="tip_pod_left" size="0.02 0.015 0.01" pos="0 0.0554838 0.0109903" type="box" rgba="0.62 0.64 0.68 1" mass="0.0295248"/>
                          <site name="accel_1" size="0.008" pos="0.200858 0.0554838 0.0129903" rgba="0.1 0.4 0.9 1"/>
                          <site name="accel_2" size="0.008" pos="-0.200858 0.0554838 0.0129903" rgba="0.1 0.4 0.9 1"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="wing_right_1" pos="0 -0.497912 0">
        <joint name="wing_right_1_bending" stiffness="4976.76" damping="0.21122" axis="1 0 0"/>
        <joint name="wing_right_1_torsion" stiffness="6960.55" damping="0.295415" axis="0 1 0"/>
        <geom name="wing_right_1" pos="0 2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_1"/>
        <geom name="wing_right_1_le_flange" pos="-1.38778e-15 1.8735e-16 1.12757e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_1_le_flange"/>
        <geom name="wing_right_1_te_flange" pos="1.27676e-15 1.73472e-16 1.04083e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_1_te_flange"/>
        <body name="wing_right_2" pos="0 -0.0704838 0">
          <joint name="wing_right_2_bending" stiffness="2269.94" damping="0.0963391" axis="1 0 0"/>
          <joint name="wing_right_2_torsion" stiffness="3173.31" damping="0.134679" axis="0 1 0"/>
          <geom name="wing_right_2" pos="0 2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_2"/>
          <geom name="wing_right_2_le_flange" pos="-1.55431e-15 2.15106e-16 -8.67362e-19" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_2_le_flange"/>
          <geom name="wing_right_2_te_flange" pos="1.55431e-15 2.15106e-16 1.30104e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_2_te_flange"/>
          <body name="wing_right_3" pos="0 -0.0704838 0">
            <joint name="wing_right_3_bending" stiffness="2066.15" damping="0.08769" axis="1 0 0"/>
            <joint name="wing_right_3_torsion" stiffness="2886.95" damping="0.122526" axis="0 1 0"/>
            <geom name="wing_right_3" pos="0 2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_3"/>
            <geom name="wing_right_3_le_flange" pos="-1.41553e-15 2.01228e-16 1.17094e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_3_le_flange"/>
            <geom name="wing_right_3_te_flange" pos="1.41553e-15 2.01228e-16 1.17094e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_3_te_flange"/>
            <body name="wing_right_4" pos="0 -0.0704838 0">
              <joint name="wing_right_4_bending" stiffness="1876.34" damping="0.0796344" axis="1 0 0"/>
              <joint name="wing_right_4_torsion" stiffness="2620.26" damping="0.111207" axis="0 1 0"/>
              <geom name="wing_right_4" pos="0 2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_4"/>
              <geom name="wing_right_4_le_flange" pos="-1.41553e-15 2.01228e-16 1.17094e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_4_le_flange"/>
              <geom name="wing_right_4_te_flange" pos="1.41553e-15 2.01228e-16 1.17094e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_4_te_flange"/>
              <body name="wing_right_5" pos="0 -0.0704838 0">
                <joint name="wing_right_5_bending" stiffness="1699.87" damping="0.0721448" axis="1 0 0"/>
                <joint name="wing_right_5_torsion" stiffness="2372.34" damping="0.100685" axis="0 1 0"/>
                <geom name="wing_right_5" pos="0 2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_5"/>
                <geom name="wing_right_5_le_flange" pos="-1.38778e-15 2.01228e-16 2.47198e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_5_le_flange"/>
                <geom name="wing_right_5_te_flange" pos="1.27676e-15 1.8735e-16 1.04083e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_5_te_flange"/>
                <body name="wing_right_6" pos="0 -0.0704838 0">
                  <joint name="wing_right_6_bending" stiffness="1536.1" damping="0.0651941" axis="1 0 0"/>
                  <joint name="wing_right_6_torsion" stiffness="2142.28" damping="0.0909214" axis="0 1 0"/>
                  <geom name="wing_right_6" pos="0 2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_6"/>
                  <geom name="wing_right_6_le_flange" pos="-1.44329e-15 2.15106e-16 2.49366e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_6_le_flange"/>
                  <geom name="wing_right_6_te_flange" pos="1.44329e-15 2.15106e-16 -1.40946e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_6_te_flange"/>
                  <site name="gust_right_attach" size="0.006" pos="0.117738 -0.0352419 -0.00113763"/>
                  <body name="wing_right_7" pos="0 -0.0704838 0">
                    <joint name="wing_right_7_bending" stiffness="1384.41" damping="0.0587562" axis="1 0 0"/>
                    <joint name="wing_right_7_torsion" stiffness="1929.23" damping="0.081879" axis="0 1 0"/>
                    <geom name="wing_right_7" pos="0 2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_7"/>
                    <geom name="wing_right_7_le_flange" pos="-1.52656e-15 2.35922e-16 -2.1684e-19" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_7_le_flange"/>
                    <geom name="wing_right_7_te_flange" pos="1.52656e-15 2.35922e-16 1.25767e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_7_te_flange"/>
                    <body name="wing_right_8" pos="0 -0.0704838 0">
                      <joint name="wing_right_8_bending" stiffness="1244.2" damping="0.0528054" axis="1 0 0"/>
                      <joint name="wing_right_8_torsion" stiffness="1732.32" damping="0.073522" axis="0 1 0"/>
                      <geom name="wing_right_8" pos="0 2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_8"/>
                      <geom name="wing_right_8_le_flange" pos="-1.41553e-15 2.15106e-16 -8.67362e-19" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_8_le_flange"/>
                      <geom name="wing_right_8_te_flange" pos="1.41553e-15 2.15106e-16 3.68629e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_8_te_flange"/>
                      <body name="wing_right_9" pos="0 -0.0704838 0">
                        <joint name="wing_right_9_bending" stiffness="1114.87" damping="0.0473167" axis="1 0 0"/>
                        <joint name="wing_right_9_torsion" stiffness="1550.74" damping="0.0658154" axis="0 1 0"/>
                        <geom name="wing_right_9" pos="0 2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_9"/>
                        <geom name="wing_right_9_le_flange" pos="-1.38778e-15 2.15106e-16 1.14925e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_9_le_flange"/>
                        <geom name="wing_right_9_te_flange" pos="1.38778e-15 2.15106e-16 1.14925e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_9_te_flange"/>
                        <site name="aileron_right_attach" size="0.006" pos="-0.157204 0 -0.00105576"/>
                        <body name="wing_right_10" pos="0 -0.0704838 0">
                          <joint name="wing_right_10_bending" stiffness="995.861" damping="0.0422657" axis="1 0 0"/>
                          <joint name="wing_right_10_torsion" stiffness="1383.67" damping="0.0587249" axis="0 1 0"/>
                          <geom name="wing_right_10" pos="0 2.77556e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_10"/>
                          <geom name="wing_right_10_le_flange" pos="-1.249e-15 2.01228e-16 1.04083e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_10_le_flange"/>
                          <geom name="wing_right_10_te_flange" pos="1.36002e-15 2.15106e-16 1.12757e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_10_te_flange"/>
                          <geom name="tip_pod_right" size="0.02 0.015 0.01" pos="0 -0.0554838 0.0109903" type="box" rgba="0.62 0.64 0.68 1" mass="0.0295248"/>
                          <site name="accel_3" size="0.008" pos="0.200858 -0.0554838 0.0129903" rgba="0.1 0.4 0.9 1"/>
                          <site name="accel_4" size="0.008" pos="-0.200858 -0.0554838 0.0129903" rgba="0.1 0.4 0.9 1"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="gust_left_housing" pos="0.117735 0.885463 1.03197">
      <geom name="gust_left_housing" size="0.025 0.05" pos="0 0 -0.05" type="cylinder" rgba="0.15 0.15 0.18 1" mass="1"/>
    </body>
    <body name="gust_left_armature" pos="0.117735 0.885463 1.09197">
      <joint name="gust_left_armature" type="slide" range="-0.00635 0.00635" damping="2" limited="false"/>
      <geom name="gust_left_armature" size="0.012 0.03" pos="0 0 -0.03" type="cylinder" rgba="0.75 0.45 0.1 1" mass="0.09"/>
      <site name="gust_left_rod"/>
    </body>
    <body name="aileron_left_housing" pos="-0.157206 1.06158 1.02629">
      <geom name="aileron_left_housing" size="0.025 0.05" pos="0 0 -0.05" type="cylinder" rgba="0.15 0.15 0.18 1" mass="1"/>
    </body>
    <body name="aileron_left_armature" pos="-0.157206 1.06158 1.08629">
      <joint name="aileron_left_armature" type="slide" range="-0.00635 0.00635" damping="2" limited="false"/>
      <geom name="aileron_left_armature" size="0.012 0.03" pos="0 0 -0.03" type="cylinder" rgba="0.75 0.45 0.1 1" mass="0.09"/>
      <site name="aileron_left_rod"/>
    </body>
    <body name="gust_right_housing" pos="0.117735 -0.885463 1.03197">
      <geom name="gust_right_housing" size="0.025 0.05" pos="0 0 -0.05" type="cylinder" rgba="0.15 0.15 0.18 1" mass="1"/>
    </body>
    <body name="gust_right_armature" pos="0.117735 -0.885463 1.09197">
      <joint name="gust_right_armature" type="slide" range="-0.00635 0.00635" damping="2" limited="false"/>
      <geom name="gust_right_armature" size="0.012 0.03" pos="0 0 -0.03" type="cylinder" rgba="0.75 0.45 0.1 1" mass="0.09"/>
      <site name="gust_right_rod"/>
    </body>
    <body name="aileron_right_housing" pos="-0.157206 -1.06158 1.02629">
      <geom name="aileron_right_housing" size="0.025 0.05" pos="0 0 -0.05" type="cylinder" rgba="0.15 0.15 0.18 1" mass="1"/>
    </body>
    <body name="aileron_right_armature" pos="-0.157206 -1.06158 1.08629">
      <joint name="aileron_right_armature" type="slide" range="-0.00635 0.00635" damping="2" limited="false"/>
      <geom name="aileron_right_armature" size="0.012 0.03" pos="0 0 -0.03" type="cylinder" rgba="0.75 0.45 0.1 1" mass="0.09"/>
      <site name="aileron_right_rod"/>
    </body>
  </worldbody>

  <tendon>
    <spatial name="spring_fwd_left" width="0.006" stiffness="600" damping="3" rgba="0.3 0.3 0.35 1" springlength="0.428734">
      <site site="anchor_fwd_left"/>
      <site site="leg_fwd_left_foot"/>
    </spatial>
    <spatial name="spring_fwd_right" width="0.006" stiffness="600" damping="3" rgba="0.3 0.3 0.35 1" springlength="0.428734">
      <site site="anchor_fwd_right"/>
      <site site="leg_fwd_right_foot"/>
    </spatial>
    <spatial name="spring_aft_left" width="0.006" stiffness="600" damping="3" rgba="0.3 0.3 0.35 1" springlength="0.264996">
      <site site="anchor_aft_left"/>
      <site site="leg_aft_left_foot"/>
    </spatial>
    <spatial name="spring_aft_right" width="0.006" stiffness="600" damping="3" rgba="0.3 0.3 0.35 1" springlength="0.264996">
      <site site="anchor_aft_right"/>
      <site site="leg_aft_right_foot"/>
    </spatial>
    <spatial name="stinger_gust_left" rgba="0.85 0.85 0.2 1" springlength="0.106896">
      <site site="gust_left_rod"/>
      <site site="gust_left_attach"/>
    </spatial>
    <spatial name="stinger_aileron_left" rgba="0.85 0.85 0.2 1" springlength="0.112655">
      <site site="aileron_left_rod"/>
      <site site="aileron_left_attach"/>
    </spatial>
    <spatial name="stinger_gust_right" rgba="0.85 0.85 0.2 1" springlength="0.106896">
      <site site="gust_right_rod"/>
      <site site="gust_right_attach"/>
    </spatial>
    <spatial name="stinger_aileron_right" rgba="0.85 0.85 0.2 1" springlength="0.112655">
      <site site="aileron_right_rod"/>
      <site site="aileron_right_attach"/>
    </spatial>
    <fixed name="modal_damper_bending_1_sym" damping="6.76975" springlength="0">
      <joint joint="susp_x" coef="0.00199566"/>
      <joint joint="susp_y" coef="-5.29937e-12"/>
      <joint joint="susp_z" coef="-0.220232"/>
      <joint joint="susp_roll" coef="1.72165e-12"/>
      <joint joint="susp_pitch" coef="-0.00544134"/>
      <joint joint="susp_yaw" coef="1.60881e-12"/>
      <joint joint="fuselage_fwd_1_bending" coef="0.368241"/>
      <joint joint="fuselage_fwd_2_bending" coef="0.162304"/>
      <joint joint="fuselage_aft_1_bending" coef="-0.38846"/>
      <joint joint="fuselage_aft_2_bending" coef="-0.16021"/>
      <joint joint="wing_left_1_bending" coef="0.591055"/>
      <joint joint="wing_left_1_torsion" coef="0.00187049"/>
      <joint joint="wing_left_2_bending" coef="0.514645"/>
      <joint joint="wing_left_2_torsion" coef="0.00175657"/>
      <joint joint="wing_left_3_bending" coef="0.436398"/>
      <joint joint="wing_left_3_torsion" coef="0.00162298"/>
      <joint joint="wing_left_4_bending" coef="0.35767"/>
      <joint joint="wing_left_4_torsion" coef="0.00147162"/>
      <joint joint="wing_left_5_bending" coef="0.280451"/>
      <joint joint="wing_left_5_torsion" coef="0.00130436"/>
      <joint joint="wing_left_6_bending" coef="0.207205"/>
      <joint joint="wing_left_6_torsion" coef="0.00112307"/>
      <joint joint="wing_left_7_bending" coef="0.140704"/>
      <joint joint="wing_left_7_torsion" coef="0.000929593"/>
      <joint joint="wing_left_8_bending" coef="0.083864"/>
      <joint joint="wing_left_8_torsion" coef="0.000714609"/>
      <joint joint="wing_left_9_bending" coef="0.0396034"/>
      <joint joint="wing_left_9_torsion" coef="0.000480651"/>
      <joint joint="wing_left_10_bending" coef="0.0107122"/>
      <joint joint="wing_left_10_torsion" coef="0.000230248"/>
      <joint joint="wing_right_1_bending" coef="-0.591055"/>
      <joint joint="wing_right_1_torsion" coef="0.00187049"/>
      <joint joint="wing_right_2_bending" coef="-0.514645"/>
      <joint joint="wing_right_2_torsion" coef="0.00175657"/>
      <joint joint="wing_right_3_bending" coef="-0.436398"/>
      <joint joint="wing_right_3_torsion" coef="0.00162298"/>
      <joint joint="wing_right_4_bending" coef="-0.35767"/>
      <joint joint="wing_right_4_torsion" coef="0.00147162"/>
      <joint joint="wing_right_5_bending" coef="-0.280451"/>
      <joint joint="wing_right_5_torsion" coef="0.00130436"/>
      <joint joint="wing_right_6_bending" coef="-0.207205"/>
      <joint joint="wing_right_6_torsion" coef="0.00112307"/>
      <joint joint="wing_right_7_bending" coef="-0.140704"/>
      <joint joint="wing_right_7_torsion" coef="0.000929593"/>
      <joint joint="wing_right_8_bending" coef="-0.083864"/>
      <joint joint="wing_right_8_torsion" coef="0.000714609"/>
      <joint joint="wing_right_9_bending" coef="-0.0396034"/>
      <joint joint="wing_right_9_torsion" coef="0.000480651"/>
      <joint joint="wing_right_10_bending" coef="-0.0107122"/>
      <joint joint="wing_right_10_torsion" coef="0.000230248"/>
      <joint joint="gust_left_armature" coef="0.017364"/>
      <joint joint="aileron_left_armature" coef="0.0375699"/>
      <joint joint="gust_right_armature" coef="0.017364"/>
      <joint joint="aileron_right_armature" coef="0.0375699"/>
    </fixed>
    <fixed name="modal_damper_bending_1_asym" damping="10.6003" springlength="0">
      <joint joint="susp_y" coef="0.0514015"/>
      <joint joint="susp_z" coef="2.47882e-12"/>
      <joint joint="susp_roll" coef="-0.116213"/>
      <joint joint="susp_pitch" coef="-1.1989e-12"/>
      <joint joint="susp_yaw" coef="-0.00303596"/>
      <joint joint="fuselage_fwd_1_bending" coef="-1.63848e-12"/>
      <joint joint="fuselage_fwd_1_torsion" coef="-0.0861036"/>
      <joint joint="fuselage_fwd_2_bending" coef="-7.27028e-13"/>
      <joint joint="fuselage_aft_1_bending" coef="1.41593e-12"/>
      <joint joint="fuselage_aft_1_torsion" coef="-0.0845214"/>
      <joint joint="fuselage_aft_2_bending" coef="5.86196e-13"/>
      <joint joint="wing_left_1_bending" coef="0.35207"/>
      <joint joint="wing_left_1_torsion" coef="0.0026567"/>
      <joint joint="wing_left_2_bending" coef="0.329305"/>
      <joint joint="wing_left_2_torsion" coef="0.00263845"/>
      <joint joint="wing_left_3_bending" coef="0.297747"/>
      <joint joint="wing_left_3_torsion" coef="0.00254759"/>
      <joint joint="wing_left_4_bending" coef="0.258313"/>
      <joint joint="wing_left_4_torsion" coef="0.00239026"/>
      <joint joint="wing_left_5_bending" coef="0.21293"/>
      <joint joint="wing_left_5_torsion" coef="0.00217294"/>
      <joint joint="wing_left_6_bending" coef="0.164347"/>
      <joint joint="wing_left_6_torsion" coef="0.00190241"/>
      <joint joint="wing_left_7_bending" coef="0.115923"/>
      <joint joint="wing_left_7_torsion" coef="0.00158562"/>
      <joint joint="wing_left_8_bending" coef="0.0714032"/>
      <joint joint="wing_left_8_torsion" coef="0.00122424"/>
      <joint joint="wing_left_9_bending" coef="0.0346852"/>
      <joint joint="wing_left_9_torsion" coef="0.000825631"/>
      <joint joint="wing_left_10_bending" coef="0.00960912"/>
      <joint joint="wing_left_10_torsion" coef="0.000397086"/>
      <joint joint="wing_right_1_bending" coef="0.35207"/>
      <joint joint="wing_right_1_torsion" coef="-0.0026567"/>
      <joint joint="wing_right_2_bending" coef="0.329305"/>
      <joint joint="wing_right_2_torsion" coef="-0.00263845"/>
      <joint joint="wing_right_3_bending" coef="0.297747"/>
      <joint joint="wing_right_3_torsion" coef="-0.00254759"/>
      <joint joint="wing_right_4_bending" coef="0.258313"/>
      <joint joint="wing_right_4_torsion" coef="-0.00239026"/>
      <joint joint="wing_right_5_bending" coef="0.21293"/>
      <joint joint="wing_right_5_torsion" coef="-0.00217294"/>
      <joint joint="wing_right_6_bending" coef="0.164347"/>
      <joint joint="wing_right_6_torsion" coef="-0.00190241"/>
      <joint joint="wing_right_7_bending" coef="0.115923"/>
      <joint joint="wing_right_7_torsion" coef="-0.00158562"/>
      <joint joint="wing_right_8_bending" coef="0.0714032"/>
      <joint joint="wing_right_8_torsion" coef="-0.00122424"/>
      <joint joint="wing_right_9_bending" coef="0.0346852"/>
      <joint joint="wing_right_9_torsion" coef="-0.000825631"/>
      <joint joint="wing_right_10_bending" coef="0.00960912"/>
      <joint joint="wing_right_10_torsion" coef="-0.000397086"/>
      <joint joint="gust_left_armature" coef="0.00396963"/>
      <joint joint="aileron_left_armature" coef="0.0288351"/>
      <joint joint="gust_right_armature" coef="-0.00396963"/>
      <joint joint="aileron_right_armature" coef="-0.0288351"/>
    </fixed>
    <fixed name="modal_damper_torsion_1_sym" damping="11.0128" springlength="0">
      <joint joint="susp_x" coef="0.000493691"/>
      <joint joint="susp_y" coef="-6.87199e-13"/>
      <joint joint="susp_z" coef="0.0367314"/>
      <joint joint="susp_roll" coef="-1.93196e-12"/>
      <joint joint="susp_pitch" coef="0.0200968"/>
      <joint joint="susp_yaw" coef="4.98906e-13"/>
      <joint joint="fuselage_fwd_1_bending" coef="0.120564"/>
      <joint joint="fuselage_fwd_2_bending" coef="0.0547778"/>
      <joint joint="fuselage_aft_1_bending" coef="0.149697"/>
      <joint joint="fuselage_aft_2_bending" coef="0.0648565"/>
      <joint joint="wing_left_1_bending" coef="0.0219349"/>
      <joint joint="wing_left_1_torsion" coef="-0.200356"/>
      <joint joint="wing_left_2_bending" coef="0.0189636"/>
      <joint joint="wing_left_2_torsion" coef="-0.197397"/>
      <joint joint="wing_left_3_bending" coef="0.0159084"/>
      <joint joint="wing_left_3_torsion" coef="-0.188495"/>
      <joint joint="wing_left_4_bending" coef="0.0128501"/>
      <joint joint="wing_left_4_torsion" coef="-0.174267"/>
      <joint joint="wing_left_5_bending" coef="0.00989735"/>
      <joint joint="wing_left_5_torsion" coef="-0.15547"/>
      <joint joint="wing_left_6_bending" coef="0.00716819"/>
      <joint joint="wing_left_6_torsion" coef="-0.132967"/>
      <joint joint="wing_left_7_bending" coef="0.00477208"/>
      <joint joint="wing_left_7_torsion" coef="-0.107703"/>
      <joint joint="wing_left_8_bending" coef="0.00279595"/>
      <joint joint="wing_left_8_torsion" coef="-0.0807664"/>
      <joint joint="wing_left_9_bending" coef="0.00130372"/>
      <joint joint="wing_left_9_torsion" coef="-0.0531562"/>
      <joint joint="wing_left_10_bending" coef="0.000349353"/>
      <joint joint="wing_left_10_torsion" coef="-0.0258529"/>
      <joint joint="wing_right_1_bending" coef="-0.0219349"/>
      <joint joint="wing_right_1_torsion" coef="-0.200356"/>
      <joint joint="wing_right_2_bending" coef="-0.0189636"/>
      <joint joint="wing_right_2_torsion" coef="-0.197397"/>
      <joint joint="wing_right_3_bending" coef="-0.0159084"/>
      <joint joint="wing_right_3_torsion" coef="-0.188495"/>
      <joint joint="wing_right_4_bending" coef="-0.0128501"/>
      <joint joint="wing_right_4_torsion" coef="-0.174267"/>
      <joint joint="wing_right_5_bending" coef="-0.00989735"/>
      <joint joint="wing_right_5_torsion" coef="-0.15547"/>
      <joint joint="wing_right_6_bending" coef="-0.00716819"/>
      <joint joint="wing_right_6_torsion" coef="-0.132967"/>
      <joint joint="wing_right_7_bending" coef="-0.00477208"/>
      <joint joint="wing_right_7_torsion" coef="-0.107703"/>
      <joint joint="wing_right_8_bending" coef="-0.00279595"/>
      <joint joint="wing_right_8_torsion" coef="-0.0807664"/>
      <joint joint="wing_right_9_bending" coef="-0.00130372"/>
      <joint joint="wing_right_9_torsion" coef="-0.0531562"/>
      <joint joint="wing_right_10_bending" coef="-0.000349353"/>
      <joint joint="wing_right_10_torsion" coef="-0.0258529"/>
      <joint joint="gust_left_armature" coef="0.0248152"/>
      <joint joint="aileron_left_armature" coef="-0.0436479"/>
      <joint joint="gust_right_armature" coef="0.0248152"/>
      <joint joint="aileron_right_armature" coef="-0.0436479"/>
    </fixed>
    <fixed name="modal_damper_torsion_1_asym" damping="10.9968" springlength="0">
      <joint joint="susp_y" coef="0.000512041"/>
      <joint joint="susp_z" coef="-5.49276e-12"/>
      <joint joint="susp_roll" coef="0.0480829"/>
      <joint joint="susp_yaw" coef="-6.45841e-05"/>
      <joint joint="fuselage_fwd_1_bending" coef="-4.49733e-12"/>
      <joint joint="fuselage_fwd_1_torsion" coef="-0.00245624"/>
      <joint joint="fuselage_fwd_2_bending" coef="-2.0418e-12"/>
      <joint joint="fuselage_aft_1_bending" coef="-4.74181e-12"/>
      <joint joint="fuselage_aft_1_torsion" coef="-0.00321925"/>
      <joint joint="fuselage_aft_2_bending" coef="-2.05821e-12"/>
      <joint joint="wing_left_1_bending" coef="0.0229103"/>
      <joint joint="wing_left_1_torsion" coef="-0.201332"/>
      <joint joint="wing_left_2_bending" coef="0.02032"/>
      <joint joint="wing_left_2_torsion" coef="-0.198213"/>
      <joint joint="wing_left_3_bending" coef="0.0174928"/>
      <joint joint="wing_left_3_torsion" coef="-0.189162"/>
      <joint joint="wing_left_4_bending" coef="0.0145002"/>
      <joint joint="wing_left_4_torsion" coef="-0.1748"/>
      <joint joint="wing_left_5_bending" coef="0.0114581"/>
      <joint joint="wing_left_5_torsion" coef="-0.155883"/>
      <joint joint="wing_left_6_bending" coef="0.00850896"/>
      <joint joint="wing_left_6_torsion" coef="-0.133278"/>
      <joint joint="wing_left_7_bending" coef="0.00580159"/>
      <joint joint="wing_left_7_torsion" coef="-0.107928"/>
      <joint joint="wing_left_8_bending" coef="0.00347472"/>
      <joint joint="wing_left_8_torsion" coef="-0.0809185"/>
      <joint joint="wing_left_9_bending" coef="0.00165197"/>
      <joint joint="wing_left_9_torsion" coef="-0.0532487"/>
      <joint joint="wing_left_10_bending" coef="0.00045013"/>
      <joint joint="wing_left_10_torsion" coef="-0.0258961"/>
      <joint joint="wing_right_1_bending" coef="0.0229103"/>
      <joint joint="wing_right_1_torsion" coef="0.201332"/>
      <joint joint="wing_right_2_bending" coef="0.02032"/>
      <joint joint="wing_right_2_torsion" coef="0.198213"/>
      <joint joint="wing_right_3_bending" coef="0.0174928"/>
      <joint joint="wing_right_3_torsion" coef="0.189162"/>
      <joint joint="wing_right_4_bending" coef="0.0145002"/>
      <joint joint="wing_right_4_torsion" coef="0.1748"/>
      <joint joint="wing_right_5_bending" coef="0.0114581"/>
      <joint joint="wing_right_5_torsion" coef="0.155883"/>
      <joint joint="wing_right_6_bending" coef="0.00850896"/>
      <joint joint="wing_right_6_torsion" coef="0.133278"/>
      <joint joint="wing_right_7_bending" coef="0.00580159"/>
      <joint joint="wing_right_7_torsion" coef="0.107928"/>
      <joint joint="wing_right_8_bending" coef="0.00347472"/>
      <joint joint="wing_right_8_torsion" coef="0.0809185"/>
      <joint joint="wing_right_9_bending" coef="0.00165197"/>
      <joint joint="wing_right_9_torsion" coef="0.0532487"/>
      <joint joint="wing_right_10_bending" coef="0.00045013"/>
      <joint joint="wing_right_10_torsion" coef="0.0258961"/>
      <joint joint="gust_left_armature" coef="0.0247534"/>
      <joint joint="aileron_left_armature" coef="-0.0435286"/>
      <joint joint="gust_right_armature" coef="-0.0247534"/>
      <joint joint="aileron_right_armature" coef="0.0435286"/>
    </fixed>
    <fixed name="modal_damper_bending_2_sym" damping="4.82982" springlength="0">
      <joint joint="susp_x" coef="0.000415824"/>
      <joint joint="susp_z" coef="-0.039011"/>
      <joint joint="susp_roll" coef="-4.84577e-12"/>
      <joint joint="susp_pitch" coef="0.00707555"/>
      <joint joint="fuselage_fwd_1_bending" coef="1.0216"/>
      <joint joint="fuselage_fwd_2_bending" coef="0.47997"/>
      <joint joint="fuselage_aft_1_bending" coef="-1.08513"/>
      <joint joint="fuselage_aft_2_bending" coef="-0.487859"/>
      <joint joint="wing_left_1_bending" coef="0.0880534"/>
      <joint joint="wing_left_1_torsion" coef="0.00483084"/>
      <joint joint="wing_left_2_bending" coef="0.0446899"/>
      <joint joint="wing_left_2_torsion" coef="0.00419622"/>
      <joint joint="wing_left_3_bending" coef="0.00555549"/>
      <joint joint="wing_left_3_torsion" coef="0.00350703"/>
      <joint joint="wing_left_4_bending" coef="-0.0263346"/>
      <joint joint="wing_left_4_torsion" coef="0.00284667"/>
      <joint joint="wing_left_5_bending" coef="-0.0478271"/>
      <joint joint="wing_left_5_torsion" coef="0.00229162"/>
      <joint joint="wing_left_6_bending" coef="-0.0569488"/>
      <joint joint="wing_left_6_torsion" coef="0.00190242"/>
      <joint joint="wing_left_7_bending" coef="-0.0538141"/>
      <joint joint="wing_left_7_torsion" coef="0.0017167"/>
      <joint joint="wing_left_8_bending" coef="-0.0410043"/>
      <joint joint="wing_left_8_torsion" coef="0.00138292"/>
      <joint joint="wing_left_9_bending" coef="-0.0233644"/>
      <joint joint="wing_left_9_torsion" coef="0.000952978"/>
      <joint joint="wing_left_10_bending" coef="-0.00730231"/>
      <joint joint="wing_left_10_torsion" coef="0.000489313"/>
      <joint joint="wing_right_1_bending" coef="-0.0880534"/>
      <joint joint="wing_right_1_torsion" coef="0.00483084"/>
      <joint joint="wing_right_2_bending" coef="-0.0446899"/>
      <joint joint="wing_right_2_torsion" coef="0.00419622"/>
      <joint joint="wing_right_3_bending" coef="-0.00555549"/>
      <joint joint="wing_right_3_torsion" coef="0.00350703"/>
      <joint joint="wing_right_4_bending" coef="0.0263346"/>
      <joint joint="wing_right_4_torsion" coef="0.00284667"/>
      <joint joint="wing_right_5_bending" coef="0.0478271"/>
      <joint joint="wing_right_5_torsion" coef="0.00229162"/>
      <joint joint="wing_right_6_bending" coef="0.0569488"/>
      <joint joint="wing_right_6_torsion" coef="0.00190242"/>
      <joint joint="wing_right_7_bending" coef="0.0538141"/>
      <joint joint="wing_right_7_torsion" coef="0.0017167"/>
      <joint joint="wing_right_8_bending" coef="0.0410043"/>
      <joint joint="wing_right_8_torsion" coef="0.00138292"/>
      <joint joint="wing_right_9_bending" coef="0.0233644"/>
      <joint joint="wing_right_9_torsion" coef="0.000952978"/>
      <joint joint="wing_right_10_bending" coef="0.00730231"/>
      <joint joint="wing_right_10_torsion" coef="0.000489313"/>
      <joint joint="gust_left_armature" coef="0.0244002"/>
      <joint joint="aileron_left_armature" coef="-0.00266709"/>
      <joint joint="gust_right_armature" coef="0.0244002"/>
      <joint joint="aileron_right_armature" coef="-0.00266709"/>
    </fixed>
    <fixed name="modal_damper_bending_2_asym" damping="5.25377" springlength="0">
      <joint joint="susp_y" coef="0.00201101"/>
      <joint joint="susp_z" coef="-1.35332e-11"/>
      <joint joint="susp_roll" coef="-0.0631555"/>
      <joint joint="susp_pitch" coef="6.11259e-13"/>
      <joint joint="susp_yaw" coef="-0.000122535"/>
      <joint joint="fuselage_fwd_1_bending" coef="-1.01251e-10"/>
      <joint joint="fuselage_fwd_1_torsion" coef="-0.122718"/>
      <joint joint="fuselage_fwd_2_bending" coef="-4.86789e-11"/>
      <joint joint="fuselage_aft_1_bending" coef="1.10193e-10"/>
      <joint joint="fuselage_aft_1_torsion" coef="-0.143999"/>
      <joint joint="fuselage_aft_2_bending" coef="5.10682e-11"/>
      <joint joint="wing_left_1_bending" coef="0.0955381"/>
      <joint joint="wing_left_1_torsion" coef="0.000879454"/>
      <joint joint="wing_left_2_bending" coef="0.0577379"/>
      <joint joint="wing_left_2_torsion" coef="0.00112516"/>
      <joint joint="wing_left_3_bending" coef="0.0178426"/>
      <joint joint="wing_left_3_torsion" coef="0.00172407"/>
      <joint joint="wing_left_4_bending" coef="-0.0192343"/>
      <joint joint="wing_left_4_torsion" coef="0.00256337"/>
      <joint joint="wing_left_5_bending" coef="-0.0476642"/>
      <joint joint="wing_left_5_torsion" coef="0.00349645"/>
      <joint joint="wing_left_6_bending" coef="-0.062806"/>
      <joint joint="wing_left_6_torsion" coef="0.00436743"/>
      <joint joint="wing_left_7_bending" coef="-0.0628587"/>
      <joint joint="wing_left_7_torsion" coef="0.00503703"/>
      <joint joint="wing_left_8_bending" coef="-0.049759"/>
      <joint joint="wing_left_8_torsion" coef="0.00475527"/>
      <joint joint="wing_left_9_bending" coef="-0.0291203"/>
      <joint joint="wing_left_9_torsion" coef="0.00363073"/>
      <joint joint="wing_left_10_bending" coef="-0.00927513"/>
      <joint joint="wing_left_10_torsion" coef="0.00191551"/>
      <joint joint="wing_right_1_bending" coef="0.0955381"/>
      <joint joint="wing_right_1_torsion" coef="-0.000879454"/>
      <joint joint="wing_right_2_bending" coef="0.0577379"/>
      <joint joint="wing_right_2_torsion" coef="-0.00112516"/>
      <joint joint="wing_right_3_bending" coef="0.0178426"/>
      <joint joint="wing_right_3_torsion" coef="-0.00172407"/>
      <joint joint="wing_right_4_bending" coef="-0.0192343"/>
      <joint joint="wing_right_4_torsion" coef="-0.00256337"/>
      <joint joint="wing_right_5_bending" coef="-0.0476642"/>
      <joint joint="wing_right_5_torsion" coef="-0.00349645"/>
      <joint joint="wing_right_6_bending" coef="-0.062806"/>
      <joint joint="wing_right_6_torsion" coef="-0.00436743"/>
      <joint joint="wing_right_7_bending" coef="-0.0628587"/>
      <joint joint="wing_right_7_torsion" coef="-0.00503703"/>
      <joint joint="wing_right_8_bending" coef="-0.049759"/>
      <joint joint="wing_right_8_torsion" coef="-0.00475527"/>
      <joint joint="wing_right_9_bending" coef="-0.0291203"/>
      <joint joint="wing_right_9_torsion" coef="-0.00363073"/>
      <joint joint="wing_right_10_bending" coef="-0.00927513"/>
      <joint joint="wing_right_10_torsion" coef="-0.00191551"/>
      <joint joint="gust_left_armature" coef="0.0326575"/>
      <joint joint="aileron_left_armature" coef="0.00161822"/>
      <joint joint="gust_right_armature" coef="-0.0326575"/>
      <joint joint="aileron_right_armature" coef="-0.00161822"/>
    </fixed>
  </tendon>

  <actuator>
    <general name="stinger_gust_left" tendon="stinger_gust_left" ctrllimited="false" biastype="affine" gainprm="0" biasprm="19999.1 -200000 -5"/>
    <general name="coil_gust_left" joint="gust_left_armature" ctrllimited="false"/>
    <general name="stinger_aileron_left" tendon="stinger_aileron_left" ctrllimited="false" biastype="affine" gainprm="0" biasprm="19999.1 -200000 -5"/>
    <general name="coil_aileron_left" joint="aileron_left_armature" ctrllimited="false"/>
    <general name="stinger_gust_right" tendon="stinger_gust_right" ctrllimited="false" biastype="affine" gainprm="0" biasprm="19999.1 -200000 -5"/>
    <general name="coil_gust_right" joint="gust_right_armature" ctrllimited="false"/>
    <general name="stinger_aileron_right" tendon="stinger_aileron_right" ctrllimited="false" biastype="affine" gainprm="0" biasprm="19999.1 -200000 -5"/>
    <general name="coil_aileron_right" joint="aileron_right_armature" ctrllimited="false"/>
  </actuator>

  <sensor>

    <actuatorfrc actuator="stinger_gust_left" name="force_gust_left"/>
    <jointpos joint="gust_left_armature" name="encoder_gust_left"/>

    <actuatorfrc actuator="stinger_aileron_left" name="force_aileron_left"/>
    <jointpos joint="aileron_left_armature" name="encoder_aileron_left"/>

    <actuatorfrc actuator="stinger_gust_right" name="force_gust_right"/>
    <jointpos joint="gust_right_armature" name="encoder_gust_right"/>

    <actuatorfrc actuator="stinger_aileron_right" name="force_aileron_right"/>
    <jointpos joint="aileron_right_armature" name="encoder_aileron_right"/>
    <accelerometer site="accel_1" name="accel_1"/>
    <accelerometer site="accel_2" name="accel_2"/>
    <accelerometer site="accel_3" name="accel_3"/>
    <accelerometer site="accel_4" name="accel_4"/>
  </sensor>

  <keyframe>
    <key name="equilibrium" qpos="-2.98821e-06 0 1.37989e-11 0 9.22265e-06 0 0.000394939 0 0.00034582 -0.000616948 0 -0.00050944 -0.00414145 -5.00553e-06 -0.00726119 -1.09787e-05 -0.00622361 -1.20668e-05 -0.00517984 -1.32939e-05 -0.00414291 -1.4682e-05 -0.00313017 -1.62576e-05 -0.00218705 -7.1906e-05 -0.00135136 -8.00758e-05 -0.000644757 -8.94504e-05 -0.000184533 -6.86326e-10 0.00414145 -5.00553e-06 0.00726119 -1.09787e-05 0.00622361 -1.20668e-05 0.00517984 -1.32939e-05 0.00414291 -1.4682e-05 0.00313017 -1.62576e-05 0.00218705 -7.1906e-05 0.00135136 -8.00758e-05 0.000644757 -8.94504e-05 0.000184533 -6.86326e-10 -2.61731e-08 -1.62475e-08 -2.61731e-08 -1.62475e-08"/>
  </keyframe>
</mujoco>
