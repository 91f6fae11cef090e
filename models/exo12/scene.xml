<mujoco model="exo12 scene">
  <!-- Viewing scene for exo12 (menagerie style): the robot, a floor, a light. wbc's plant builds
       its own ground around exo12.xml; this file is for `python -m mujoco.viewer` and checks. -->
  <include file="exo12.xml"/>

  <statistic center="0 0 0.9" extent="1.8"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="140" elevation="-20"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.25 0.3 0.35" rgb2="0.35 0.4 0.45"
             width="300" height="300" mark="edge" markrgb="0.5 0.5 0.5"/>
    <material name="grid" texture="grid" texrepeat="5 5" texuniform="true" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 3.5" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="grid" contype="1" conaffinity="1"
          friction="1 0.02 0.001" condim="3"/>
  </worldbody>

  <keyframe>
    <!-- standing: knees 0.35 rad, hips -0.175, ankles -0.175 (feet flat); pelvis height
         0.09 + 0.84 cos(0.175) = 0.917170292680144 m puts the soles on the floor -->
    <key name="stand"
         qpos="0 0 0.917170292680144 1 0 0 0
               -0.175 0 0 0.35 -0.175 0
               -0.175 0 0 0.35 -0.175 0"/>
  </keyframe>
</mujoco>
