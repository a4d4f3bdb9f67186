<mujoco model="ironbird_nominal">
  <compiler angle="radian" meshdir="assets"/>

  <option timestep="0.0005">
    <flag contact="disable" warmstart="disable"/>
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
    <mesh name="wing_carry_through" content_type="model/stl" file="wing_carry_through.stl" inertia="exact"/>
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
    <site name="anchor_fwd_left" size="0.015" pos="0.18 0.05 1.94092"/>
    <site name="anchor_fwd_right" size="0.015" pos="0.18 -0.05 1.94092"/>
    <site name="anchor_aft_left" size="0.015" pos="-0.18 0.05 1.94092"/>
    <site name="anchor_aft_right" size="0.015" pos="-0.18 -0.05 1.94092"/>
    <body name="fuselage_centre" pos="0 0 1.2">
      <joint name="susp_x" type="slide" axis="1 0 0"/>
      <joint name="susp_y" type="slide" axis="0 1 0"/>
      <joint name="susp_z" type="slide"/>
      <joint name="susp_roll" axis="1 0 0"/>
      <joint name="susp_pitch" axis="0 1 0"/>
      <joint name="susp_yaw"/>
      <geom name="fuselage_centre" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fuselage_centre"/>
      <geom name="centre_ballast_left" size="0.08 0.025 0.0592936" pos="0.225819 0.164101 0" type="box" rgba="0.62 0.64 0.68 1" mass="14.9406"/>
      <geom name="centre_ballast_right" size="0.08 0.025 0.0592936" pos="0.225819 -0.164101 0" type="box" rgba="0.62 0.64 0.68 1" mass="14.9406"/>
      <geom name="leg_fwd_left" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="leg_fwd_left"/>
      <geom name="leg_fwd_right" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="leg_fwd_right"/>
      <geom name="leg_aft_left" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="leg_aft_left"/>
      <geom name="leg_aft_right" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="leg_aft_right"/>
      <site name="leg_fwd_left_foot" size="0.01" pos="0.18 0.05 0.140919"/>
      <site name="leg_fwd_right_foot" size="0.01" pos="0.18 -0.05 0.140919"/>
      <site name="leg_aft_left_foot" size="0.01" pos="-0.18 0.05 0.140919"/>
      <site name="leg_aft_right_foot" size="0.01" pos="-0.18 -0.05 0.140919"/>
      <body name="fuselage_fwd_1" pos="0.4 0 0">
        <joint name="fuselage_fwd_1_bending" stiffness="905627" damping="96.09" axis="0 1 0"/>
        <joint name="fuselage_fwd_1_torsion" stiffness="46792.6" damping="4.96485" axis="1 0 0"/>
        <geom name="fuselage_fwd_1" pos="-7.77156e-16 0 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fuselage_fwd_1"/>
        <body name="fuselage_fwd_2" pos="0.295853 0 0">
          <joint name="fuselage_fwd_2_bending" stiffness="452813" armature="0.0326838" damping="48.045" axis="0 1 0"/>
          <geom name="fuselage_fwd_2" pos="-7.77156e-16 0 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fuselage_fwd_2"/>
          <geom name="nose_ballast_left" size="0.03 0.02 0.02" pos="0.265853 0.215301 -0.0809185" type="box" rgba="0.62 0.64 0.68 1" mass="3.00018"/>
          <geom name="nose_ballast_right" size="0.03 0.02 0.02" pos="0.265853 -0.215301 -0.0809185" type="box" rgba="0.62 0.64 0.68 1" mass="3.00018"/>
        </body>
      </body>
      <body name="fuselage_aft_1" pos="-0.4 0 0">
        <joint name="fuselage_aft_1_bending" stiffness="609500" damping="64.67" axis="0 1 0"/>
        <joint name="fuselage_aft_1_torsion" stiffness="27163.8" damping="2.88217" axis="1 0 0"/>
        <geom name="fuselage_aft_1" pos="1.33227e-15 0 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fuselage_aft_1"/>
        <body name="fuselage_aft_2" pos="-0.50964 0 0">
          <joint name="fuselage_aft_2_bending" stiffness="304750" damping="32.335" axis="0 1 0"/>
          <geom name="fuselage_aft_2" pos="1.33227e-15 0 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fuselage_aft_2"/>
          <geom name="stabiliser" pos="2.22045e-15 0 3.33067e-16" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="stabiliser"/>
          <geom name="fin" pos="1.11022e-15 0 4.996e-16" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="fin"/>
          <geom name="tail_ballast_left" size="0.03 0.02 0.015" pos="-0.41964 0.261331 -0.0779185" type="box" rgba="0.62 0.64 0.68 1" mass="3.70889"/>
          <geom name="tail_ballast_right" size="0.03 0.02 0.015" pos="-0.41964 -0.261331 -0.0779185" type="box" rgba="0.62 0.64 0.68 1" mass="3.70889"/>
        </body>
      </body>
      <body name="wing_carry_through">
        <joint name="fuselage_wing_mount_heave" type="slide" stiffness="200000" damping="21.2207"/>
        <joint name="fuselage_wing_mount_pitch" stiffness="5521.4" damping="0.585839" axis="0 1 0"/>
        <geom name="wing_carry_through" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_carry_through"/>
        <body name="wing_left_1" pos="0 0.194102 0">
          <joint name="wing_left_1_bending" stiffness="3298.26" damping="0.349957" axis="1 0 0"/>
          <joint name="wing_left_1_torsion" stiffness="4621.99" damping="0.490408" axis="0 1 0"/>
          <geom name="wing_left_1" pos="0 -2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_1"/>
          <geom name="wing_left_1_le_flange" pos="-1.249e-15 -1.80411e-16 -1.73472e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_1_le_flange"/>
          <geom name="wing_left_1_te_flange" pos="1.249e-15 -1.80411e-16 1.01915e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_1_te_flange"/>
          <body name="wing_left_2" pos="0 0.0627378 0">
            <joint name="wing_left_2_bending" stiffness="1524.5" damping="0.161754" axis="1 0 0"/>
            <joint name="wing_left_2_torsion" stiffness="2135.68" damping="0.226602" axis="0 1 0"/>
            <geom name="wing_left_2" pos="0 -2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_2"/>
            <geom name="wing_left_2_le_flange" pos="-1.13798e-15 -1.66533e-16 -2.60209e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_2_le_flange"/>
            <geom name="wing_left_2_te_flange" pos="1.13798e-15 -1.66533e-16 3.31766e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_2_te_flange"/>
            <body name="wing_left_3" pos="0 0.0627378 0">
              <joint name="wing_left_3_bending" stiffness="1406.32" armature="6.72048e-05" damping="0.149215" axis="1 0 0"/>
              <joint name="wing_left_3_torsion" stiffness="1969.46" damping="0.208966" axis="0 1 0"/>
              <geom name="wing_left_3" pos="0 -2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_3"/>
              <geom name="wing_left_3_le_flange" pos="-1.13798e-15 -1.66533e-16 9.1073e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_3_le_flange"/>
              <geom name="wing_left_3_te_flange" pos="1.05471e-15 -1.52656e-16 8.45678e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_3_te_flange"/>
              <body name="wing_left_4" pos="0 0.0627378 0">
                <joint name="wing_left_4_bending" stiffness="1294.43" armature="0.000224728" damping="0.137343" axis="1 0 0"/>
                <joint name="wing_left_4_torsion" stiffness="1812.09" damping="0.192269" axis="0 1 0"/>
                <geom name="wing_left_4" pos="0 -2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_4"/>
                <geom name="wing_left_4_le_flange" pos="-1.05471e-15 -1.52656e-16 8.23994e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_4_le_flange"/>
                <geom name="wing_left_4_te_flange" pos="1.05471e-15 -1.52656e-16 8.23994e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_4_te_flange"/>
                <body name="wing_left_5" pos="0 0.0627378 0">
                  <joint name="wing_left_5_bending" stiffness="1188.65" damping="0.126119" axis="1 0 0"/>
                  <joint name="wing_left_5_torsion" stiffness="1663.34" damping="0.176486" axis="0 1 0"/>
                  <geom name="wing_left_5" pos="0 -2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_5"/>
                  <geom name="wing_left_5_le_flange" pos="-1.249e-15 -1.80411e-16 9.54098e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_5_le_flange"/>
                  <geom name="wing_left_5_te_flange" pos="1.249e-15 -1.80411e-16 9.54098e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_5_te_flange"/>
                  <body name="wing_left_6" pos="0 0.0627378 0">
                    <joint name="wing_left_6_bending" stiffness="1088.8" armature="7.09648e-05" damping="0.115526" axis="1 0 0"/>
                    <joint name="wing_left_6_torsion" stiffness="1522.96" damping="0.161592" axis="0 1 0"/>
                    <geom name="wing_left_6" pos="0 -2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_6"/>
                    <geom name="wing_left_6_le_flange" pos="-1.13798e-15 -1.66533e-16 8.67362e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_6_le_flange"/>
                    <geom name="wing_left_6_te_flange" pos="1.13798e-15 -1.66533e-16 8.67362e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_6_te_flange"/>
                    <site name="gust_left_attach" size="0.006" pos="0.107606 0.0313689 -0.00100909"/>
                    <body name="wing_left_7" pos="0 0.0627378 0">
                      <joint name="wing_left_7_bending" stiffness="994.728" armature="9.13583e-06" damping="0.105544" axis="1 0 0"/>
                      <joint name="wing_left_7_torsion" stiffness="1390.72" damping="0.14756" axis="0 1 0"/>
                      <geom name="wing_left_7" pos="0 -2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_7"/>
                      <geom name="wing_left_7_le_flange" pos="-1.249e-15 -1.80411e-16 2.12504e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_7_le_flange"/>
                      <geom name="wing_left_7_te_flange" pos="1.249e-15 -1.80411e-16 9.32414e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_7_te_flange"/>
                      <body name="wing_left_8" pos="0 0.0627378 0">
                        <joint name="wing_left_8_bending" stiffness="906.248" armature="5.0552e-05" damping="0.0961559" axis="1 0 0"/>
                        <joint name="wing_left_8_torsion" stiffness="1266.35" damping="0.134364" axis="0 1 0"/>
                        <geom name="wing_left_8" pos="0 -2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_8"/>
                        <geom name="wing_left_8_le_flange" pos="-1.13798e-15 -1.66533e-16 -3.46945e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_8_le_flange"/>
                        <geom name="wing_left_8_te_flange" pos="1.13798e-15 -1.66533e-16 3.23092e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_8_te_flange"/>
                        <body name="wing_left_9" pos="0 0.0627378 0">
                          <joint name="wing_left_9_bending" stiffness="823.191" damping="0.0873433" axis="1 0 0"/>
                          <joint name="wing_left_9_torsion" stiffness="1149.64" damping="0.12198" axis="0 1 0"/>
                          <geom name="wing_left_9" pos="0 -2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_9"/>
                          <geom name="wing_left_9_le_flange" pos="-1.13798e-15 -1.66533e-16 -3.68629e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_9_le_flange"/>
                          <geom name="wing_left_9_te_flange" pos="1.13798e-15 -1.66533e-16 3.20924e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_9_te_flange"/>
                          <site name="aileron_left_attach" size="0.006" pos="-0.150649 0 -0.000932706"/>
                          <body name="wing_left_10" pos="0 0.0627378 0">
                            <joint name="wing_left_10_bending" stiffness="745.386" armature="0.000182429" damping="0.0790879" axis="1 0 0"/>
                            <joint name="wing_left_10_torsion" stiffness="1040.32" damping="0.110381" axis="0 1 0"/>
                            <geom name="wing_left_10" pos="0 -2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_10"/>
                            <geom name="wing_left_10_le_flange" pos="-9.4369e-16 -1.38778e-16 6.72205e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_10_le_flange"/>
                            <geom name="wing_left_10_te_flange" pos="9.4369e-16 -1.38778e-16 6.72205e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_left_10_te_flange"/>
                            <geom name="tip_pod_left" size="0.02 0.015 0.01" pos="0 0.0477378 0.0108716" type="box" rgba="0.62 0.64 0.68 1" mass="0.000325003"/>
                            <site name="accel_1" size="0.008" pos="0.200213 0.0477378 0.0128716" rgba="0.1 0.4 0.9 1"/>
                            <site name="accel_2" size="0.008" pos="-0.200213 0.0477378 0.0128716" rgba="0.1 0.4 0.9 1"/>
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
        <body name="wing_right_1" pos="0 -0.194102 0">
          <joint name="wing_right_1_bending" stiffness="3298.26" damping="0.349957" axis="1 0 0"/>
          <joint name="wing_right_1_torsion" stiffness="4621.99" damping="0.490408" axis="0 1 0"/>
          <geom name="wing_right_1" pos="0 2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_1"/>
          <geom name="wing_right_1_le_flange" pos="-1.249e-15 1.80411e-16 1.01915e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_1_le_flange"/>
          <geom name="wing_right_1_te_flange" pos="1.33227e-15 1.94289e-16 2.29851e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_1_te_flange"/>
          <body name="wing_right_2" pos="0 -0.0627378 0">
            <joint name="wing_right_2_bending" stiffness="1524.5" damping="0.161754" axis="1 0 0"/>
            <joint name="wing_right_2_torsion" stiffness="2135.68" damping="0.226602" axis="0 1 0"/>
            <geom name="wing_right_2" pos="0 2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_2"/>
            <geom name="wing_right_2_le_flange" pos="-1.249e-15 1.80411e-16 -1.36609e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_2_le_flange"/>
            <geom name="wing_right_2_te_flange" pos="1.249e-15 1.80411e-16 2.21177e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_2_te_flange"/>
            <body name="wing_right_3" pos="0 -0.0627378 0">
              <joint name="wing_right_3_bending" stiffness="1406.32" armature="8.73058e-05" damping="0.149215" axis="1 0 0"/>
              <joint name="wing_right_3_torsion" stiffness="1969.46" damping="0.208966" axis="0 1 0"/>
              <geom name="wing_right_3" pos="0 2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_3"/>
              <geom name="wing_right_3_le_flange" pos="-1.13798e-15 1.66533e-16 9.1073e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_3_le_flange"/>
              <geom name="wing_right_3_te_flange" pos="1.05471e-15 1.52656e-16 8.45678e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_3_te_flange"/>
              <body name="wing_right_4" pos="0 -0.0627378 0">
                <joint name="wing_right_4_bending" stiffness="1294.43" armature="0.000201328" damping="0.137343" axis="1 0 0"/>
                <joint name="wing_right_4_torsion" stiffness="1812.09" damping="0.192269" axis="0 1 0"/>
                <geom name="wing_right_4" pos="0 2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_4"/>
                <geom name="wing_right_4_le_flange" pos="-1.05471e-15 1.52656e-16 8.23994e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_4_le_flange"/>
                <geom name="wing_right_4_te_flange" pos="1.05471e-15 1.52656e-16 8.23994e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_4_te_flange"/>
                <body name="wing_right_5" pos="0 -0.0627378 0">
                  <joint name="wing_right_5_bending" stiffness="1188.65" damping="0.126119" axis="1 0 0"/>
                  <joint name="wing_right_5_torsion" stiffness="1663.34" damping="0.176486" axis="0 1 0"/>
                  <geom name="wing_right_5" pos="0 2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_5"/>
                  <geom name="wing_right_5_le_flange" pos="-1.249e-15 1.80411e-16 9.54098e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_5_le_flange"/>
                  <geom name="wing_right_5_te_flange" pos="1.249e-15 1.80411e-16 9.54098e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_5_te_flange"/>
                  <body name="wing_right_6" pos="0 -0.0627378 0">
                    <joint name="wing_right_6_bending" stiffness="1088.8" armature="7.37875e-05" damping="0.115526" axis="1 0 0"/>
                    <joint name="wing_right_6_torsion" stiffness="1522.96" damping="0.161592" axis="0 1 0"/>
                    <geom name="wing_right_6" pos="0 2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_6"/>
                    <geom name="wing_right_6_le_flange" pos="-1.13798e-15 1.66533e-16 8.67362e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_6_le_flange"/>
                    <geom name="wing_right_6_te_flange" pos="1.249e-15 1.80411e-16 9.32414e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_6_te_flange"/>
                    <site name="gust_right_attach" size="0.006" pos="0.107606 -0.0313689 -0.00100909"/>
                    <body name="wing_right_7" pos="0 -0.0627378 0">
                      <joint name="wing_right_7_bending" stiffness="994.728" armature="1.27839e-05" damping="0.105544" axis="1 0 0"/>
                      <joint name="wing_right_7_torsion" stiffness="1390.72" damping="0.14756" axis="0 1 0"/>
                      <geom name="wing_right_7" pos="0 2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_7"/>
                      <geom name="wing_right_7_le_flange" pos="-1.249e-15 1.80411e-16 9.32414e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_7_le_flange"/>
                      <geom name="wing_right_7_te_flange" pos="1.13798e-15 1.66533e-16 -3.46945e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_7_te_flange"/>
                      <body name="wing_right_8" pos="0 -0.0627378 0">
                        <joint name="wing_right_8_bending" stiffness="906.248" armature="4.64095e-05" damping="0.0961559" axis="1 0 0"/>
                        <joint name="wing_right_8_torsion" stiffness="1266.35" damping="0.134364" axis="0 1 0"/>
                        <geom name="wing_right_8" pos="0 2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_8"/>
                        <geom name="wing_right_8_le_flange" pos="-1.13798e-15 1.66533e-16 -1.53957e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_8_le_flange"/>
                        <geom name="wing_right_8_te_flange" pos="1.13798e-15 1.66533e-16 2.0383e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_8_te_flange"/>
                        <body name="wing_right_9" pos="0 -0.0627378 0">
                          <joint name="wing_right_9_bending" stiffness="823.191" damping="0.0873433" axis="1 0 0"/>
                          <joint name="wing_right_9_torsion" stiffness="1149.64" damping="0.12198" axis="0 1 0"/>
                          <geom name="wing_right_9" pos="0 2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_9"/>
                          <geom name="wing_right_9_le_flange" pos="-1.13798e-15 1.66533e-16 -1.56125e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_9_le_flange"/>
                          <geom name="wing_right_9_te_flange" pos="1.249e-15 1.80411e-16 2.08167e-17" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_9_te_flange"/>
                          <site name="aileron_right_attach" size="0.006" pos="-0.150649 0 -0.000932706"/>
                          <body name="wing_right_10" pos="0 -0.0627378 0">
                            <joint name="wing_right_10_bending" stiffness="745.386" armature="0.000178431" damping="0.0790879" axis="1 0 0"/>
                            <joint name="wing_right_10_torsion" stiffness="1040.32" damping="0.110381" axis="0 1 0"/>
                            <geom name="wing_right_10" pos="0 2.498e-16 0" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_10"/>
                            <geom name="wing_right_10_le_flange" pos="-9.4369e-16 1.38778e-16 6.72205e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_10_le_flange"/>
                            <geom name="wing_right_10_te_flange" pos="9.4369e-16 1.38778e-16 6.72205e-18" quat="1 0 0 0" type="mesh" rgba="0.62 0.64 0.68 1" density="7850" mesh="wing_right_10_te_flange"/>
                            <geom name="tip_pod_right" size="0.02 0.015 0.01" pos="0 -0.0477378 0.0108716" type="box" rgba="0.62 0.64 0.68 1" mass="0.000325003"/>
                            <site name="accel_3" size="0.008" pos="0.200213 -0.0477378 0.0128716" rgba="0.1 0.4 0.9 1"/>
                            <site name="accel_4" size="0.008" pos="-0.200213 -0.0477378 0.0128716" rgba="0.1 0.4 0.9 1"/>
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
    </body>
    <body name="gust_left_housing" pos="0.107605 0.539066 1.0324">
      <geom name="gust_left_housing" size="0.025 0.05" pos="0 0 -0.05" type="cylinder" rgba="0.15 0.15 0.18 1" mass="1"/>
    </body>
    <body name="gust_left_armature" pos="0.107605 0.539066 1.0924">
      <joint name="gust_left_armature" type="slide" range="-0.00635 0.00635" damping="2" limited="false"/>
      <geom name="gust_left_armature" size="0.012 0.03" pos="0 0 -0.03" type="cylinder" rgba="0.75 0.45 0.1 1" mass="0.09"/>
      <site name="gust_left_rod"/>
    </body>
    <body name="aileron_left_housing" pos="-0.15065 0.69583 1.02748">
      <geom name="aileron_left_housing" size="0.025 0.05" pos="0 0 -0.05" type="cylinder" rgba="0.15 0.15 0.18 1" mass="1"/>
    </body>
    <body name="aileron_left_armature" pos="-0.15065 0.69583 1.08748">
      <joint name="aileron_left_armature" type="slide" range="-0.00635 0.00635" damping="2" limited="false"/>
      <geom name="aileron_left_armature" size="0.012 0.03" pos="0 0 -0.03" type="cylinder" rgba="0.75 0.45 0.1 1" mass="0.09"/>
      <site name="aileron_left_rod"/>
    </body>
    <body name="gust_right_housing" pos="0.107605 -0.539066 1.0324">
      <geom name="gust_right_housing" size="0.025 0.05" pos="0 0 -0.05" type="cylinder" rgba="0.15 0.15 0.18 1" mass="1"/>
    </body>
    <body name="gust_right_armature" pos="0.107605 -0.539066 1.0924">
      <joint name="gust_right_armature" type="slide" range="-0.00635 0.00635" damping="2" limited="false"/>
      <geom name="gust_right_armature" size="0.012 0.03" pos="0 0 -0.03" type="cylinder" rgba="0.75 0.45 0.1 1" mass="0.09"/>
      <site name="gust_right_rod"/>
    </body>
    <body name="aileron_right_housing" pos="-0.15065 -0.69583 1.02748">
      <geom name="aileron_right_housing" size="0.025 0.05" pos="0 0 -0.05" type="cylinder" rgba="0.15 0.15 0.18 1" mass="1"/>
    </body>
    <body name="aileron_right_armature" pos="-0.15065 -0.69583 1.08748">
      <joint name="aileron_right_armature" type="slide" range="-0.00635 0.00635" damping="2" limited="false"/>
      <geom name="aileron_right_armature" size="0.012 0.03" pos="0 0 -0.03" type="cylinder" rgba="0.75 0.45 0.1 1" mass="0.09"/>
      <site name="aileron_right_rod"/>
    </body>
  </worldbody>

  <tendon>
    <spatial name="spring_fwd_left" width="0.006" stiffness="600" damping="3" rgba="0.3 0.3 0.35 1" springlength="0.355602">
      <site site="anchor_fwd_left"/>
      <site site="leg_fwd_left_foot"/>
    </spatial>
    <spatial name="spring_fwd_right" width="0.006" stiffness="600" damping="3" rgba="0.3 0.3 0.35 1" springlength="0.355602">
      <site site="anchor_fwd_right"/>
      <site site="leg_fwd_right_foot"/>
    </spatial>
    <spatial name="spring_aft_left" width="0.006" stiffness="600" damping="3" rgba="0.3 0.3 0.35 1" springlength="0.227077">
      <site site="anchor_aft_left"/>
      <site site="leg_aft_left_foot"/>
    </spatial>
    <spatial name="spring_aft_right" width="0.006" stiffness="600" damping="3" rgba="0.3 0.3 0.35 1" springlength="0.227077">
      <site site="anchor_aft_right"/>
      <site site="leg_aft_right_foot"/>
    </spatial>
    <spatial name="stinger_gust_left" rgba="0.85 0.85 0.2 1" springlength="0.106595">
      <site site="gust_left_rod"/>
      <site site="gust_left_attach"/>
    </spatial>
    <spatial name="stinger_aileron_left" rgba="0.85 0.85 0.2 1" springlength="0.111587">
      <site site="aileron_left_rod"/>
      <site site="aileron_left_attach"/>
    </spatial>
    <spatial name="stinger_gust_right" rgba="0.85 0.85 0.2 1" springlength="0.106595">
      <site site="gust_right_rod"/>
      <site site="gust_right_attach"/>
    </spatial>
    <spatial name="stinger_aileron_right" rgba="0.85 0.85 0.2 1" springlength="0.111587">
      <site site="aileron_right_rod"/>
      <site site="aileron_right_attach"/>
    </spatial>
    <fixed name="leg_fwd_left_foot_damper_x" damping="3" springlength="0">
      <joint joint="susp_x" coef="1"/>
      <joint joint="susp_pitch" coef="0.140916"/>
      <joint joint="susp_yaw" coef="-0.05"/>
    </fixed>
    <fixed name="leg_fwd_left_foot_damper_y" damping="3" springlength="0">
      <joint joint="susp_y" coef="1"/>
      <joint joint="susp_roll" coef="-0.140916"/>
      <joint joint="susp_yaw" coef="0.18"/>
    </fixed>
    <fixed name="leg_fwd_right_foot_damper_x" damping="3" springlength="0">
      <joint joint="susp_x" coef="1"/>
      <joint joint="susp_pitch" coef="0.140916"/>
      <joint joint="susp_yaw" coef="0.05"/>
    </fixed>
    <fixed name="leg_fwd_right_foot_damper_y" damping="3" springlength="0">
      <joint joint="susp_y" coef="1"/>
      <joint joint="susp_roll" coef="-0.140916"/>
      <joint joint="susp_yaw" coef="0.18"/>
    </fixed>
    <fixed name="leg_aft_left_foot_damper_x" damping="3" springlength="0">
      <joint joint="susp_x" coef="1"/>
      <joint joint="susp_pitch" coef="0.140921"/>
      <joint joint="susp_yaw" coef="-0.05"/>
    </fixed>
    <fixed name="leg_aft_left_foot_damper_y" damping="3" springlength="0">
      <joint joint="susp_y" coef="1"/>
      <joint joint="susp_roll" coef="-0.140921"/>
      <joint joint="susp_yaw" coef="-0.18"/>
    </fixed>
    <fixed name="leg_aft_right_foot_damper_x" damping="3" springlength="0">
      <joint joint="susp_x" coef="1"/>
      <joint joint="susp_pitch" coef="0.140921"/>
      <joint joint="susp_yaw" coef="0.05"/>
    </fixed>
    <fixed name="leg_aft_right_foot_damper_y" damping="3" springlength="0">
      <joint joint="susp_y" coef="1"/>
      <joint joint="susp_roll" coef="-0.140921"/>
      <joint joint="susp_yaw" coef="-0.18"/>
    </fixed>
    <fixed name="modal_damper_bending_1_sym" damping="6.60699" springlength="0">
      <joint joint="susp_z" coef="0.206608"/>
      <joint joint="fuselage_fwd_1_bending" coef="-0.1517"/>
      <joint joint="fuselage_fwd_2_bending" coef="-0.0658862"/>
      <joint joint="fuselage_aft_1_bending" coef="0.348094"/>
      <joint joint="fuselage_aft_2_bending" coef="0.143001"/>
      <joint joint="fuselage_wing_mount_heave" coef="-1.93564"/>
      <joint joint="wing_left_1_bending" coef="-0.46697"/>
      <joint joint="wing_left_2_bending" coef="-0.403769"/>
      <joint joint="wing_left_3_bending" coef="-0.340302"/>
      <joint joint="wing_left_4_bending" coef="-0.277452"/>
      <joint joint="wing_left_5_bending" coef="-0.216458"/>
      <joint joint="wing_left_6_bending" coef="-0.159186"/>
      <joint joint="wing_left_7_bending" coef="-0.107516"/>
      <joint joint="wing_left_8_bending" coef="-0.0636074"/>
      <joint joint="wing_left_9_bending" coef="-0.0296246"/>
      <joint joint="wing_right_1_bending" coef="0.46697"/>
      <joint joint="wing_right_2_bending" coef="0.403769"/>
      <joint joint="wing_right_3_bending" coef="0.340307"/>
      <joint joint="wing_right_4_bending" coef="0.277447"/>
      <joint joint="wing_right_5_bending" coef="0.216458"/>
      <joint joint="wing_right_6_bending" coef="0.159187"/>
      <joint joint="wing_right_7_bending" coef="0.107516"/>
      <joint joint="wing_right_8_bending" coef="0.0636071"/>
      <joint joint="wing_right_9_bending" coef="0.0296246"/>
      <joint joint="gust_left_armature" coef="-0.0220185"/>
      <joint joint="aileron_left_armature" coef="-0.0442081"/>
      <joint joint="gust_right_armature" coef="-0.0220185"/>
      <joint joint="aileron_right_armature" coef="-0.0442081"/>
    </fixed>
    <fixed name="modal_damper_bending_1_asym" damping="9.85837" springlength="0">
      <joint joint="susp_y" coef="-0.0438533"/>
      <joint joint="susp_roll" coef="0.0930747"/>
      <joint joint="fuselage_fwd_1_torsion" coef="0.148201"/>
      <joint joint="fuselage_aft_1_torsion" coef="0.291645"/>
      <joint joint="wing_left_1_bending" coef="-0.321719"/>
      <joint joint="wing_left_2_bending" coef="-0.287511"/>
      <joint joint="wing_left_3_bending" coef="-0.250303"/>
      <joint joint="wing_left_4_bending" coef="-0.210482"/>
      <joint joint="wing_left_5_bending" coef="-0.168953"/>
      <joint joint="wing_left_6_bending" coef="-0.127558"/>
      <joint joint="wing_left_7_bending" coef="-0.0882129"/>
      <joint joint="wing_left_8_bending" coef="-0.0533057"/>
      <joint joint="wing_left_9_bending" coef="-0.0252953"/>
      <joint joint="wing_left_10_bending" coef="-0.0067191"/>
      <joint joint="wing_right_1_bending" coef="-0.321719"/>
      <joint joint="wing_right_2_bending" coef="-0.287511"/>
      <joint joint="wing_right_3_bending" coef="-0.25031"/>
      <joint joint="wing_right_4_bending" coef="-0.210473"/>
      <joint joint="wing_right_5_bending" coef="-0.168952"/>
      <joint joint="wing_right_6_bending" coef="-0.127559"/>
      <joint joint="wing_right_7_bending" coef="-0.0882134"/>
      <joint joint="wing_right_8_bending" coef="-0.0533051"/>
      <joint joint="wing_right_9_bending" coef="-0.0252952"/>
      <joint joint="wing_right_10_bending" coef="-0.00671902"/>
      <joint joint="gust_left_armature" coef="-0.0103568"/>
      <joint joint="aileron_left_armature" coef="-0.0349008"/>
      <joint joint="gust_right_armature" coef="0.0103568"/>
      <joint joint="aileron_right_armature" coef="0.0349008"/>
    </fixed>
    <fixed name="modal_damper_torsion_1_sym" damping="9.79292" springlength="0">
      <joint joint="susp_z" coef="-0.040773"/>
      <joint joint="susp_pitch" coef="-0.021213"/>
      <joint joint="fuselage_fwd_1_bending" coef="-0.0505856"/>
      <joint joint="fuselage_fwd_2_bending" coef="-0.0227526"/>
      <joint joint="fuselage_aft_1_bending" coef="-0.158206"/>
      <joint joint="fuselage_aft_2_bending" coef="-0.0685583"/>
      <joint joint="fuselage_wing_mount_heave" coef="-0.105974"/>
      <joint joint="fuselage_wing_mount_pitch" coef="0.335629"/>
      <joint joint="wing_left_1_bending" coef="-0.0226369"/>
      <joint joint="wing_left_1_torsion" coef="0.159423"/>
      <joint joint="wing_left_2_bending" coef="-0.0193128"/>
      <joint joint="wing_left_2_torsion" coef="0.155067"/>
      <joint joint="wing_left_3_bending" coef="-0.0160202"/>
      <joint joint="wing_left_3_torsion" coef="0.147567"/>
      <joint joint="wing_left_4_bending" coef="-0.0128197"/>
      <joint joint="wing_left_4_torsion" coef="0.136987"/>
      <joint joint="wing_left_5_bending" coef="-0.00979387"/>
      <joint joint="wing_left_5_torsion" coef="0.123464"/>
      <joint joint="wing_left_6_bending" coef="-0.00704117"/>
      <joint joint="wing_left_6_torsion" coef="0.107216"/>
      <joint joint="wing_left_7_bending" coef="-0.00465096"/>
      <joint joint="wing_left_7_torsion" coef="0.0885458"/>
      <joint joint="wing_left_8_torsion" coef="0.0679285"/>
      <joint joint="wing_left_9_torsion" coef="0.0458551"/>
      <joint joint="wing_left_10_torsion" coef="0.0229097"/>
      <joint joint="wing_right_1_bending" coef="0.0226368"/>
      <joint joint="wing_right_1_torsion" coef="0.159423"/>
      <joint joint="wing_right_2_bending" coef="0.0193127"/>
      <joint joint="wing_right_2_torsion" coef="0.155067"/>
      <joint joint="wing_right_3_bending" coef="0.0160205"/>
      <joint joint="wing_right_3_torsion" coef="0.147567"/>
      <joint joint="wing_right_4_bending" coef="0.0128195"/>
      <joint joint="wing_right_4_torsion" coef="0.136987"/>
      <joint joint="wing_right_5_bending" coef="0.00979384"/>
      <joint joint="wing_right_5_torsion" coef="0.123464"/>
      <joint joint="wing_right_6_bending" coef="0.00704113"/>
      <joint joint="wing_right_6_torsion" coef="0.107216"/>
      <joint joint="wing_right_7_bending" coef="0.00465091"/>
      <joint joint="wing_right_7_torsion" coef="0.0885458"/>
      <joint joint="wing_right_8_torsion" coef="0.0679285"/>
      <joint joint="wing_right_9_torsion" coef="0.0458551"/>
      <joint joint="wing_right_10_torsion" coef="0.0229097"/>
      <joint joint="gust_left_armature" coef="-0.0283127"/>
      <joint joint="aileron_left_armature" coef="0.0490928"/>
      <joint joint="gust_right_armature" coef="-0.0283127"/>
      <joint joint="aileron_right_armature" coef="0.0490929"/>
    </fixed>
    <fixed name="modal_damper_torsion_1_asym" damping="10.4043" springlength="0">
      <joint joint="susp_roll" coef="-0.0401555"/>
      <joint joint="fuselage_fwd_1_torsion" coef="0.0042485"/>
      <joint joint="fuselage_aft_1_torsion" coef="0.0100063"/>
      <joint joint="wing_left_1_bending" coef="-0.0244539"/>
      <joint joint="wing_left_1_torsion" coef="0.15391"/>
      <joint joint="wing_left_2_bending" coef="-0.0211814"/>
      <joint joint="wing_left_2_torsion" coef="0.152131"/>
      <joint joint="wing_left_3_bending" coef="-0.0178476"/>
      <joint joint="wing_left_3_torsion" coef="0.146765"/>
      <joint joint="wing_left_4_bending" coef="-0.0145107"/>
      <joint joint="wing_left_4_torsion" coef="0.137835"/>
      <joint joint="wing_left_5_bending" coef="-0.0112613"/>
      <joint joint="wing_left_5_torsion" coef="0.125458"/>
      <joint joint="wing_left_6_bending" coef="-0.00822375"/>
      <joint joint="wing_left_6_torsion" coef="0.10985"/>
      <joint joint="wing_left_7_bending" coef="-0.00551492"/>
      <joint joint="wing_left_7_torsion" coef="0.091335"/>
      <joint joint="wing_left_8_bending" coef="-0.00324378"/>
      <joint joint="wing_left_8_torsion" coef="0.0704445"/>
      <joint joint="wing_left_9_torsion" coef="0.0477407"/>
      <joint joint="wing_left_10_torsion" coef="0.0239036"/>
      <joint joint="wing_right_1_bending" coef="-0.0244539"/>
      <joint joint="wing_right_1_torsion" coef="-0.15391"/>
      <joint joint="wing_right_2_bending" coef="-0.0211814"/>
      <joint joint="wing_right_2_torsion" coef="-0.152131"/>
      <joint joint="wing_right_3_bending" coef="-0.017848"/>
      <joint joint="wing_right_3_torsion" coef="-0.146765"/>
      <joint joint="wing_right_4_bending" coef="-0.0145103"/>
      <joint joint="wing_right_4_torsion" coef="-0.137835"/>
      <joint joint="wing_right_5_bending" coef="-0.0112613"/>
      <joint joint="wing_right_5_torsion" coef="-0.125458"/>
      <joint joint="wing_right_6_bending" coef="-0.00822372"/>
      <joint joint="wing_right_6_torsion" coef="-0.10985"/>
      <joint joint="wing_right_7_bending" coef="-0.00551488"/>
      <joint joint="wing_right_7_torsion" coef="-0.091335"/>
      <joint joint="wing_right_8_bending" coef="-0.00324376"/>
      <joint joint="wing_right_8_torsion" coef="-0.0704445"/>
      <joint joint="wing_right_9_torsion" coef="-0.0477407"/>
      <joint joint="wing_right_10_torsion" coef="-0.0239036"/>
      <joint joint="gust_left_armature" coef="-0.0280431"/>
      <joint joint="aileron_left_armature" coef="0.050803"/>
      <joint joint="gust_right_armature" coef="0.0280431"/>
      <joint joint="aileron_right_armature" coef="-0.050803"/>
    </fixed>
    <fixed name="modal_damper_bending_2_sym" damping="3.31127" springlength="0">
      <joint joint="susp_z" coef="0.0507311"/>
      <joint joint="fuselage_fwd_1_bending" coef="-0.178769"/>
      <joint joint="fuselage_fwd_2_bending" coef="-0.078717"/>
      <joint joint="fuselage_aft_1_bending" coef="0.372866"/>
      <joint joint="fuselage_aft_2_bending" coef="0.156599"/>
      <joint joint="fuselage_wing_mount_heave" coef="-2.0573"/>
      <joint joint="wing_left_1_bending" coef="-0.0702217"/>
      <joint joint="wing_left_2_bending" coef="-0.0284298"/>
      <joint joint="wing_left_4_bending" coef="0.0318045"/>
      <joint joint="wing_left_5_bending" coef="0.0470857"/>
      <joint joint="wing_left_6_bending" coef="0.0518148"/>
      <joint joint="wing_left_7_bending" coef="0.0466304"/>
      <joint joint="wing_left_8_bending" coef="0.0343759"/>
      <joint joint="wing_right_1_bending" coef="0.0702196"/>
      <joint joint="wing_right_2_bending" coef="0.028428"/>
      <joint joint="wing_right_4_bending" coef="-0.0317942"/>
      <joint joint="wing_right_5_bending" coef="-0.0470868"/>
      <joint joint="wing_right_6_bending" coef="-0.0518188"/>
      <joint joint="wing_right_7_bending" coef="-0.0466351"/>
      <joint joint="wing_right_8_bending" coef="-0.034373"/>
      <joint joint="gust_left_armature" coef="-0.0289083"/>
      <joint joint="gust_right_armature" coef="-0.0289087"/>
    </fixed>
    <fixed name="modal_damper_bending_2_asym" damping="3.01003" springlength="0">
      <joint joint="susp_roll" coef="0.0424087"/>
      <joint joint="fuselage_fwd_1_torsion" coef="0.0459219"/>
      <joint joint="fuselage_aft_1_torsion" coef="0.252721"/>
      <joint joint="wing_left_1_bending" coef="-0.075229"/>
      <joint joint="wing_left_2_bending" coef="-0.0399974"/>
      <joint joint="wing_left_2_torsion" coef="-0.00255217"/>
      <joint joint="wing_left_3_bending" coef="-0.00607362"/>
      <joint joint="wing_left_3_torsion" coef="-0.00289259"/>
      <joint joint="wing_left_4_bending" coef="0.0233948"/>
      <joint joint="wing_left_4_torsion" coef="-0.00337852"/>
      <joint joint="wing_left_5_bending" coef="0.0442694"/>
      <joint joint="wing_left_5_torsion" coef="-0.00395434"/>
      <joint joint="wing_left_6_bending" coef="0.0542056"/>
      <joint joint="wing_left_6_torsion" coef="-0.00454628"/>
      <joint joint="wing_left_7_bending" coef="0.0520652"/>
      <joint joint="wing_left_7_torsion" coef="-0.00507081"/>
      <joint joint="wing_left_8_bending" coef="0.0401969"/>
      <joint joint="wing_left_8_torsion" coef="-0.00478573"/>
      <joint joint="wing_left_9_bending" coef="0.022914"/>
      <joint joint="wing_left_9_torsion" coef="-0.00371428"/>
      <joint joint="wing_left_10_bending" coef="0.00707371"/>
      <joint joint="wing_right_1_bending" coef="-0.0752255"/>
      <joint joint="wing_right_2_bending" coef="-0.0399949"/>
      <joint joint="wing_right_2_torsion" coef="0.00255238"/>
      <joint joint="wing_right_3_bending" coef="-0.00607872"/>
      <joint joint="wing_right_3_torsion" coef="0.00289281"/>
      <joint joint="wing_right_4_bending" coef="0.023386"/>
      <joint joint="wing_right_4_torsion" coef="0.00337876"/>
      <joint joint="wing_right_5_bending" coef="0.0442714"/>
      <joint joint="wing_right_5_torsion" coef="0.00395458"/>
      <joint joint="wing_right_6_bending" coef="0.0542124"/>
      <joint joint="wing_right_6_torsion" coef="0.00454652"/>
      <joint joint="wing_right_7_bending" coef="0.0520736"/>
      <joint joint="wing_right_7_torsion" coef="0.00507105"/>
      <joint joint="wing_right_8_bending" coef="0.0401921"/>
      <joint joint="wing_right_8_torsion" coef="0.00478594"/>
      <joint joint="wing_right_9_bending" coef="0.0229147"/>
      <joint joint="wing_right_9_torsion" coef="0.00371444"/>
      <joint joint="wing_right_10_bending" coef="0.00707262"/>
      <joint joint="gust_left_armature" coef="-0.0391056"/>
      <joint joint="gust_right_armature" coef="0.0391072"/>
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
    <key name="equilibrium" qpos="-1.69426e-06 0 1.01977e-11 0 1.20305e-05 0 4.45682e-05 0 3.85881e-05 -0.000183452 0 -0.000151216 -0.000597655 -1.37628e-05 -0.00409913 -8.22043e-06 -0.00713274 -1.77899e-05 -0.00606458 -1.92904e-05 -0.00500352 -2.09644e-05 -0.00396218 -2.28377e-05 -0.00295691 -2.49413e-05 -0.00203664 -9.55927e-05 -0.00123666 -0.000104977 -0.000568805 -0.000115632 -0.000155348 -1.07918e-12 0.00409913 -8.22043e-06 0.00713274 -1.77899e-05 0.00606458 -1.92904e-05 0.00500352 -2.09644e-05 0.00396218 -2.28377e-05 0.00295691 -2.49413e-05 0.00203664 -9.55927e-05 0.00123666 -0.000104977 0.000568805 -0.000115632 0.000155348 -1.07918e-12 -1.66069e-08 -2.70682e-08 -1.66069e-08 -2.70682e-08"/>
  </keyframe>
</mujoco>
