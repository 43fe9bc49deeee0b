<!-- hndp catch (docs/RL.md): catch the ball launched at the arm and keep it
     in the hand. The ball starts at x = 3 m, (y, z) = (0.1, 1.7) +- 0.2 m,
     moving at (-7, 0, 0) m/s; the arm stands on a 0.4 m pedestal. -->
<mujoco model="hndp_jaco_catch">
  <include file="jaco_common.xml"/>
  <worldbody>
    <light name="sun" pos="0.5 -0.5 3" dir="-0.2 0.2 -1" directional="true" diffuse="0.5 0.5 0.5"/>
    <geom name="floor" class="scene" type="plane" size="4 4 0.05" material="floor"/>
    <geom name="pedestal" class="scene" type="box" pos="0 0 0.2" size="0.12 0.12 0.2"
          material="pedestal"/>
    <body name="jaco_mount" pos="0 0 0.4">
      <include file="jaco_arm.xml"/>
    </body>
    <body name="ball" pos="3 0.1 1.7">
      <freejoint name="ball"/>
      <geom name="ball" class="scene" type="sphere" size="0.035" mass="0.06" material="ball"/>
    </body>
    <camera name="overview" pos="1.35 -3.6 1.3" xyaxes="1 0 0 0 0.0942 0.9956" fovy="45"/>
  </worldbody>
</mujoco>
