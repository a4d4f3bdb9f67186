<mujoco model="ironbird scene">
  <!-- The Iron Bird lab: article.xml hanging from the ceiling, stingers on the floor. -->
  <include file="article.xml"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="140" elevation="-20"/>
  </visual>
  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.4 0.5 0.6" rgb2="0 0 0" width="512" height="3072"/>
    <texture type="2d" name="floor" builtin="checker" mark="edge" rgb1="0.2 0.25 0.3" rgb2="0.15 0.2 0.25" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="floor" texture="floor" texuniform="true" texrepeat="5 5" reflectance="0.1"/>
  </asset>
  <worldbody>
    <light pos="0 0 3.5" dir="0 0 -1" directional="true"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="floor" contype="0" conaffinity="0"/>
    <geom name="ceiling" type="box" size="0.6 0.4 0.01" pos="0 0 1.951" rgba="0.5 0.5 0.5 1" contype="0" conaffinity="0"/>
  </worldbody>
</mujoco>
