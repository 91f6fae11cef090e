<mujoco model="exo12">
  <!-- 12-DOF active leg exoskeleton with its phantom (dummy operator). Written for the wbc
       project, BSD-3-Clause. See README.md for every value. Kept within what both MuJoCo and
       pinocchio.buildModelFromMJCF read identically: one hinge per body, explicit inertials,
       no defaults, no includes, no frames. Sole bottoms at z = 0 in the zero posture. -->
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="implicitfast"/>
  <worldbody>
    <body name="pelvis" pos="0 0 0.93">
      <freejoint name="root"/>
      <inertial pos="-0.06038961039 0 0.06493506493" mass="7.7" fullinertia="0.2058624675 0.123274632 0.2312321645 0 0.0398051948 0"/>
      <site name="pelvis_center" pos="0 0 0" size="0.02"/>
      <geom name="pelvis_collision" type="capsule" fromto="-0.03 -0.17 0.03 -0.03 0.17 0.03" size="0.09" contype="1" conaffinity="0" rgba="0.3 0.3 0.35 1"/>
      <geom name="backpack_collision" type="box" pos="-0.17 0 0.16" size="0.04 0.13 0.1" contype="1" conaffinity="0" rgba="0.3 0.3 0.35 1"/>
      <body name="phantom" pos="0.0821554071 0 0.3017247879">
        <inertial pos="0 0 0" mass="34.3596" fullinertia="1.957954813 1.680120219 0.5647583921 0 -0.2443675608 0"/>
        <site name="phantom_center" pos="0 0 0" size="0.03"/>
        <geom name="torso_collision" type="box" pos="-0.009196196461 0 0.009846959234" quat="0.9933936052 0 0.114756896 0" size="0.11 0.16 0.26" contype="1" conaffinity="0" rgba="0.8 0.6 0.5 1"/>
        <geom name="head_collision" type="sphere" pos="0.07744286617 0 0.3798384089" size="0.1" contype="1" conaffinity="0" rgba="0.8 0.6 0.5 1"/>
        <geom name="left_arm_collision" type="capsule" fromto="0.02500343353 0.2 0.1258962157 0.02500343353 0.2 -0.4571037843" size="0.04" contype="1" conaffinity="0" rgba="0.8 0.6 0.5 1"/>
        <geom name="right_arm_collision" type="capsule" fromto="0.02500343353 -0.2 0.1258962157 0.02500343353 -0.2 -0.4571037843" size="0.04" contype="1" conaffinity="0" rgba="0.8 0.6 0.5 1"/>
      </body>
      <body name="left_hip_flex_link" pos="0 0.1 0">
        <joint name="left_hip_flexion" type="hinge" axis="0 1 0" range="-2 0.5" armature="0.15" damping="1"/>
        <inertial pos="-0.13265625 0.0103125 0" mass="1.6" fullinertia="0.002536733405 0.003797654616 0.004649388021 -0.001428003987 0 0"/>
        <body name="left_hip_abd_link" pos="0 0 0">
          <joint name="left_hip_abduction" type="hinge" axis="1 0 0" range="-0.35 0.6" armature="0.12" damping="1"/>
          <inertial pos="-0.01568181818 0.07772727273 -0.065" mass="1.1" fullinertia="0.002058470858 0.002459688007 0.002539454772 -0.000810262926 0.000826509706 0.000646833683"/>
          <body name="left_thigh" pos="0 0 0">
            <joint name="left_hip_rotation" type="hinge" axis="0 0 1" range="-0.6 0.7" armature="0.05" damping="0.5"/>
            <inertial pos="0 0.02024139741 -0.2151740843" mass="10.6712" fullinertia="0.2595847971 0.2450736056 0.04982508015 0 0 0.0316423978"/>
            <geom name="left_thigh_collision" type="capsule" fromto="0 0 -0.06 0 0 -0.36" size="0.075" contype="1" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
            <body name="left_shank" pos="0 0 -0.42">
              <joint name="left_knee" type="hinge" axis="0 1 0" range="-0.05 2.1" armature="0.15" damping="1"/>
              <inertial pos="0 0.03535386703 -0.2474159567" mass="4.5681" fullinertia="0.09342379395 0.08447937601 0.01458012093 0 0 0.01478232299"/>
              <geom name="left_shank_collision" type="capsule" fromto="0 0 -0.05 0 0 -0.36" size="0.055" contype="1" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
              <body name="left_ankle_link" pos="0 0 -0.42">
                <joint name="left_ankle_flexion" type="hinge" axis="0 1 0" range="-0.7 0.8" armature="0.1" damping="0.8"/>
                <inertial pos="-0.09657894737 0.01513157895 0" mass="0.95" fullinertia="0.00125636815 0.001515101148 0.002183344298 -0.000838315346 0 0"/>
                <body name="left_foot" pos="0 0 0">
                  <joint name="left_ankle_pronosupination" type="hinge" axis="1 0 0" range="-0.5 0.35" armature="0.05" damping="0.5"/>
                  <inertial pos="0.02646456923 0 -0.05512081726" mass="1.5809" fullinertia="0.002069345157 0.008491251964 0.00897469389 0 0.000264066892 0"/>
                  <geom name="left_sole" type="box" pos="0.035 0 -0.08" size="0.12 0.055 0.01" friction="1 0.02 0.001" condim="3" contype="1" conaffinity="0" rgba="0.2 0.2 0.2 1"/>
                  <site name="left_sole" pos="0.035 0 -0.09" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_hip_flex_link" pos="0 -0.1 0">
        <joint name="right_hip_flexion" type="hinge" axis="0 1 0" range="-2 0.5" armature="0.15" damping="1"/>
        <inertial pos="-0.13265625 -0.0103125 0" mass="1.6" fullinertia="0.002536733405 0.003797654616 0.004649388021 0.001428003987 0 0"/>
        <body name="right_hip_abd_link" pos="0 0 0">
          <joint name="right_hip_abduction" type="hinge" axis="1 0 0" range="-0.6 0.35" armature="0.12" damping="1"/>
          <inertial pos="-0.01568181818 -0.07772727273 -0.065" mass="1.1" fullinertia="0.002058470858 0.002459688007 0.002539454772 0.000810262926 0.000826509706 -0.000646833683"/>
          <body name="right_thigh" pos="0 0 0">
            <joint name="right_hip_rotation" type="hinge" axis="0 0 1" range="-0.7 0.6" armature="0.05" damping="0.5"/>
            <inertial pos="0 -0.02024139741 -0.2151740843" mass="10.6712" fullinertia="0.2595847971 0.2450736056 0.04982508015 0 0 -0.0316423978"/>
            <geom name="right_thigh_collision" type="capsule" fromto="0 0 -0.06 0 0 -0.36" size="0.075" contype="1" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
            <body name="right_shank" pos="0 0 -0.42">
              <joint name="right_knee" type="hinge" axis="0 1 0" range="-0.05 2.1" armature="0.15" damping="1"/>
              <inertial pos="0 -0.03535386703 -0.2474159567" mass="4.5681" fullinertia="0.09342379395 0.08447937601 0.01458012093 0 0 -0.01478232299"/>
              <geom name="right_shank_collision" type="capsule" fromto="0 0 -0.05 0 0 -0.36" size="0.055" contype="1" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
              <body name="right_ankle_link" pos="0 0 -0.42">
                <joint name="right_ankle_flexion" type="hinge" axis="0 1 0" range="-0.7 0.8" armature="0.1" damping="0.8"/>
                <inertial pos="-0.09657894737 -0.01513157895 0" mass="0.95" fullinertia="0.00125636815 0.001515101148 0.002183344298 0.000838315346 0 0"/>
                <body name="right_foot" pos="0 0 0">
                  <joint name="right_ankle_pronosupination" type="hinge" axis="1 0 0" range="-0.35 0.5" armature="0.05" damping="0.5"/>
                  <inertial pos="0.02646456923 0 -0.05512081726" mass="1.5809" fullinertia="0.002069345157 0.008491251964 0.00897469389 0 0.000264066892 0"/>
                  <geom name="right_sole" type="box" pos="0.035 0 -0.08" size="0.12 0.055 0.01" friction="1 0.02 0.001" condim="3" contype="1" conaffinity="0" rgba="0.2 0.2 0.2 1"/>
                  <site name="right_sole" pos="0.035 0 -0.09" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="left_hip_flexion" joint="left_hip_flexion" gear="1" ctrllimited="true" ctrlrange="-180 180"/>
    <motor name="left_hip_abduction" joint="left_hip_abduction" gear="1" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="left_hip_rotation" joint="left_hip_rotation" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="left_knee" joint="left_knee" gear="1" ctrllimited="true" ctrlrange="-200 200"/>
    <motor name="left_ankle_flexion" joint="left_ankle_flexion" gear="1" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="left_ankle_pronosupination" joint="left_ankle_pronosupination" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="right_hip_flexion" joint="right_hip_flexion" gear="1" ctrllimited="true" ctrlrange="-180 180"/>
    <motor name="right_hip_abduction" joint="right_hip_abduction" gear="1" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="right_hip_rotation" joint="right_hip_rotation" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="right_knee" joint="right_knee" gear="1" ctrllimited="true" ctrlrange="-200 200"/>
    <motor name="right_ankle_flexion" joint="right_ankle_flexion" gear="1" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="right_ankle_pronosupination" joint="right_ankle_pronosupination" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
  </actuator>
</mujoco>
