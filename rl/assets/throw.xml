<!-- hndp throw (docs/RL.md): grab the cube and throw it into the goal box.
     The context is the box's position along its slide, y = 0 +- 0.4 m at
     x = 0.85 m; the box is a mocap body the environment places per episode. -->
<mujoco model="hndp_jaco_throw">
  <include file="jaco_common.xml"/>
  <worldbody>
    <light name="sun" pos="0.5 -0.5 2.5" dir="-0.2 0.2 -1" directional="true" diffuse="0.5 0.5 0.5"/>
    <geom name="floor" class="scene" type="plane" size="3 3 0.05" material="floor"/>
    <include file="jaco_arm.xml"/>
    <body name="cube" pos="0.45 0 0.025">
      <freejoint name="cube"/>
      <geom name="cube" class="scene" type="box" size="0.025 0.025 0.025" mass="0.1"
            material="cube"/>
    </body>
    <!-- Inside 0.30 x 0.30 m, walls 0.10 m high. -->
    <body name="goal_box" mocap="true" pos="0.85 0 0" childclass="scene">
      <geom name="goal_box_floor" type="box" pos="0 0 0.005" size="0.16 0.16 0.005" material="goal_box"/>
      <geom type="box" pos="0.155 0 0.05" size="0.005 0.16 0.05" material="goal_box"/>
      <geom type="box" pos="-0.155 0 0.05" size="0.005 0.16 0.05" material="goal_box"/>
      <geom type="box" pos="0 0.155 0.05" size="0.15 0.005 0.05" material="goal_box"/>
      <geom type="box" pos="0 -0.155 0.05" size="0.15 0.005 0.05" material="goal_box"/>
    </body>
    <camera name="overview" pos="1.45 -1.3 0.95" xyaxes="0.8074 0.59 0 -0.2352 0.3219 0.9171" fovy="45"/>
  </worldbody>
  <contact>
    <exclude body1="world" body2="goal_box"/>
  </contact>
</mujoco>
