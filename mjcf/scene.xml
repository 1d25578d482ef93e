<!-- pneumarm scene: the cylindrical arm on a floor, with lights and named cameras. -->
<mujoco model="cylindrical_arm scene">
  <include file="cylindrical_arm.xml"/>

  <statistic center="0.15 0 0.6" extent="1.2"/>

  <visual>
    <!-- software rendering (OSMesa/llvmpipe) sets the budget: no multisampling, a 2048 px
         shadow map (docs/render.md has the cost of each) -->
    <headlight diffuse="0.35 0.35 0.35" ambient="0.18 0.18 0.2" specular="0.1 0.1 0.1"/>
    <rgba haze="0.12 0.16 0.22 1"/>
    <quality shadowsize="2048" offsamples="0"/>
    <map shadowclip="0.9"/>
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
    <light name="key" pos="1.2 -1.0 2.5" dir="-0.45 0.3 -0.84" directional="true" castshadow="true"
           diffuse="0.75 0.74 0.7" specular="0.3 0.3 0.3"/>
    <light name="fill" pos="-1.5 1.5 2.0" dir="0.5 -0.5 -0.7" directional="true" castshadow="false"
           diffuse="0.22 0.24 0.28" specular="0 0 0"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane" contype="0" conaffinity="0"/>
    <camera name="overview" pos="1.65 -1.45 1.2" xyaxes="0.720 0.694 0 -0.229 0.238 0.944"/>
    <camera name="top" pos="0.1 0 2.6" xyaxes="1 0 0 0 1 0"/>
    <camera name="transmission" pos="0.05 -1.2 0.45" xyaxes="0.999 0.050 0 -0.012 0.242 0.970"/>
  </worldbody>
</mujoco>
