<!-- pneumarm scene: the cylindrical arm on a floor, with lights and named cameras. -->
<mujoco model="cylindrical_arm scene">
  <include file="cylindrical_arm.xml"/>

  <statistic center="0.15 0 0.6" extent="1.2"/>

  <visual>
    <headlight diffuse="0.5 0.5 0.5" ambient="0.25 0.25 0.25" specular="0 0 0"/>
    <rgba haze="0.15 0.25 0.35 1"/>
    <quality shadowsize="4096"/>
    <global azimuth="140" elevation="-25" offwidth="1920" offheight="1080"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5"
              reflectance="0.2"/>
  </asset>

  <worldbody>
    <light name="key" pos="1.2 -1.0 2.5" dir="-0.4 0.35 -0.85" directional="true" castshadow="true"/>
    <light name="fill" pos="-1.5 1.5 2.0" dir="0.5 -0.5 -0.7" directional="true" castshadow="false"
           diffuse="0.3 0.3 0.3"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane" contype="0" conaffinity="0"/>
    <camera name="overview" pos="1.9 -1.6 1.45" xyaxes="0.64 0.77 0 -0.33 0.28 0.90"/>
    <camera name="top" pos="0.1 0 2.6" xyaxes="1 0 0 0 1 0"/>
    <camera name="transmission" pos="0.0 -1.0 0.55" xyaxes="1 0 0 0 0.35 0.94"/>
  </worldbody>
</mujoco>
