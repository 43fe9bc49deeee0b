<!-- hndp: the shared part of the Jaco task scenes (docs/RL.md): compiler and
     physics options, default classes, the servos. Included at the top level
     of every task file; the arm's body tree is jaco_arm.xml, included where
     the task mounts the arm. Written for hndp from Kinova's published
     j2n6s300 numbers; no third-party MJCF or mesh. -->
<mujoco>
  <compiler angle="radian" coordinate="local" inertiafromgeom="true"/>
  <!-- 0.01 s physics step, 5 per 0.05 s control period (20 Hz), as the
       Divide-and-Conquer Jaco environments. Euler integrates joint damping
       implicitly, which keeps the stiff servos stable at this step. -->
  <option timestep="0.01" integrator="Euler" cone="pyramidal"/>
  <size njmax="600" nconmax="150"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="1024"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.68 0.82" rgb2="0.92 0.94 0.96"
             width="256" height="256"/>
    <texture name="floor_checker" type="2d" builtin="checker" rgb1="0.78 0.78 0.76"
             rgb2="0.68 0.68 0.66" width="512" height="512"/>
    <material name="floor" texture="floor_checker" texrepeat="8 8" reflectance="0"/>
    <material name="jaco_carbon" rgba="0.16 0.17 0.19 1" specular="0.3" shininess="0.4"/>
    <material name="jaco_ring" rgba="0.55 0.58 0.62 1" specular="0.4" shininess="0.5"/>
    <material name="jaco_finger" rgba="0.30 0.31 0.33 1"/>
    <material name="cube" rgba="0.85 0.12 0.10 1"/>
    <material name="goal_box" rgba="0.15 0.35 0.80 1"/>
    <material name="ball" rgba="0.85 0.85 0.10 1"/>
    <material name="pedestal" rgba="0.45 0.42 0.38 1"/>
  </asset>

  <default>
    <!-- Collision filter: the arm (contype 2, conaffinity 1) never touches
         itself but touches objects and the scene (contype 1, conaffinity 3). -->
    <default class="jaco">
      <geom contype="2" conaffinity="1" material="jaco_carbon" condim="3" friction="1 0.005 0.0001"/>
      <joint limited="true" armature="0.05" damping="50"/>
      <default class="jaco_wrist">
        <joint damping="6"/>
      </default>
      <default class="jaco_finger">
        <geom material="jaco_finger" friction="1.5 0.005 0.0001" condim="4"/>
        <joint limited="true" range="0 0.6" armature="0.002" damping="0.12"/>
      </default>
    </default>
    <default class="scene">
      <geom contype="1" conaffinity="3" condim="3" friction="1 0.005 0.0001"/>
    </default>
  </default>

  <!-- Position servos: force = kp (ctrl - q), damping from the joint's
       `damping`; ctrlrange = the joint range, so a target never asks for a
       stop. The torque limits are the Jaco 2 actuators' (K-75 shoulder/elbow,
       K-58 wrist; docs/RL.md). Gravity and Coriolis forces are cancelled by
       the environment (qfrc_applied = qfrc_bias), not by these servos. -->
  <actuator>
    <general name="j1" joint="jaco_joint_1" gainprm="1000" biastype="affine" biasprm="0 -1000 0"
             ctrllimited="true" ctrlrange="-6.283185307179586 6.283185307179586"
             forcelimited="true" forcerange="-30 30"/>
    <general name="j2" joint="jaco_joint_2" gainprm="1000" biastype="affine" biasprm="0 -1000 0"
             ctrllimited="true" ctrlrange="0.8203047484373349 5.462880558742252"
             forcelimited="true" forcerange="-30 30"/>
    <general name="j3" joint="jaco_joint_3" gainprm="1000" biastype="affine" biasprm="0 -1000 0"
             ctrllimited="true" ctrlrange="0.33161255787892263 5.951572749300664"
             forcelimited="true" forcerange="-30 30"/>
    <general name="j4" joint="jaco_joint_4" gainprm="150" biastype="affine" biasprm="0 -150 0"
             ctrllimited="true" ctrlrange="-6.283185307179586 6.283185307179586"
             forcelimited="true" forcerange="-7 7"/>
    <general name="j5" joint="jaco_joint_5" gainprm="150" biastype="affine" biasprm="0 -150 0"
             ctrllimited="true" ctrlrange="-6.283185307179586 6.283185307179586"
             forcelimited="true" forcerange="-7 7"/>
    <general name="j6" joint="jaco_joint_6" gainprm="150" biastype="affine" biasprm="0 -150 0"
             ctrllimited="true" ctrlrange="-6.283185307179586 6.283185307179586"
             forcelimited="true" forcerange="-7 7"/>
    <general name="finger_1" joint="jaco_finger_1" gainprm="2" biastype="affine" biasprm="0 -2 0"
             ctrllimited="true" ctrlrange="0 0.6" forcelimited="true" forcerange="-1.5 1.5"/>
    <general name="finger_2" joint="jaco_finger_2" gainprm="2" biastype="affine" biasprm="0 -2 0"
             ctrllimited="true" ctrlrange="0 0.6" forcelimited="true" forcerange="-1.5 1.5"/>
    <general name="finger_3" joint="jaco_finger_3" gainprm="2" biastype="affine" biasprm="0 -2 0"
             ctrllimited="true" ctrlrange="0 0.6" forcelimited="true" forcerange="-1.5 1.5"/>
  </actuator>
</mujoco>
