<!-- hndp pick (docs/RL.md): grasp the cube and lift it as high as possible.
     The context is the cube's start (x, y) = (0.6, 0.2) +- 0.1 m. -->
<mujoco model="hndp_jaco_pick">
  <include file="jaco_common.xml"/>
  <worldbody>
    <light name="sun" pos="0.5 -0.5 2.5" dir="-0.2 0.2 -1" directional="true" diffuse="0.5 0.5 0.5"/>
    <geom name="floor" class="scene" type="plane" size="3 3 0.05" material="floor"/>
    <include file="jaco_arm.xml"/>
    <body name="cube" pos="0.6 0.2 0.025">
      <freejoint name="cube"/>
      <geom name="cube" class="scene" type="box" size="0.025 0.025 0.025" mass="0.1"
            material="cube"/>
    </body>
    <camera name="overview" pos="1.3 -0.95 0.85" xyaxes="0.8087 0.5882 0 -0.2374 0.3264 0.9149" fovy="45"/>
  </worldbody>
</mujoco>
