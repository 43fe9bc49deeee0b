<!-- hndp: a Jaco-like 6-DoF arm with a 3-finger hand (docs/RL.md), written for
     hndp from Kinova's published j2n6s300 kinematics. Included inside the body
     the task mounts it on; jaco_common.xml has its classes and servos.

     Every body frame is a standard-DH frame (Kinova's table): body i sits at
     DH frame i-1 turned by the joint offset o_i about z, and its hinge turns
     about z, so theta_i = s_i q_i + o_i with q the joint angle in Kinova's
     convention (q2 = q3 = pi: arm straight up):
       i  alpha_i  a_i  d_i    s_i  o_i
       1  pi/2     0    D1     -1   0
       2  pi       D2   0       1   -pi/2
       3  pi/2     0    -e2     1   pi/2
       4  pi/3     0    -d4b    1   0
       5  pi/3     0    -d5b    1   -pi
       6  pi       0    -d6b    1   0
     D1 0.2755, D2 0.41, D3 0.2073, D4 = D5 0.0741, D6 0.16, e2 0.0098 m, the
     wrist links bent 60 deg (2a, a = 30 deg); with L = D4 sin a / sin 2a:
       d4b = D3 + L = 0.2500816549469513, d5b = 2L = 0.08556330989390253,
       d6b = L + D6 = 0.20278165494695127.
     A child body's pos is (a_i, 0, d_i) of its parent's row and its euler
     (intrinsic x-y-z) is (alpha_i of the parent's row, 0, o of its own row).
     Geoms are capsules and cylinders between the joint centres; masses are
     those of the j2n6s300 links (docs/RL.md). -->
<mujoco>
  <body name="jaco_base" childclass="jaco">
    <geom name="jaco_base" type="cylinder" fromto="0 0 0 0 0 0.157" size="0.05" mass="0.47"/>
    <geom type="cylinder" fromto="0 0 0.150 0 0 0.157" size="0.052" material="jaco_ring"
          contype="0" conaffinity="0" mass="0"/>

    <body name="jaco_link_1" pos="0 0 0">
      <joint name="jaco_joint_1" axis="0 0 -1" range="-6.283185307179586 6.283185307179586"/>
      <geom type="cylinder" fromto="0 0 0.157 0 0 0.2755" size="0.045" mass="0.60"/>
      <geom type="capsule" fromto="0 0.05 0.2755 0 -0.03 0.2755" size="0.046" mass="0.15"/>

      <body name="jaco_link_2" pos="0 0 0.2755" euler="1.5707963267948966 0 -1.5707963267948966">
        <joint name="jaco_joint_2" axis="0 0 1" range="0.8203047484373349 5.462880558742252"/>
        <geom type="capsule" fromto="0 0 -0.06 0.41 0 -0.06" size="0.04" mass="0.85"/>
        <geom type="cylinder" fromto="0 0 -0.01 0 0 -0.085" size="0.047" material="jaco_ring"
              mass="0.07"/>
        <geom type="cylinder" fromto="0.41 0 -0.01 0.41 0 -0.085" size="0.043" material="jaco_ring"
              mass="0.07"/>

        <body name="jaco_link_3" pos="0.41 0 0" euler="3.141592653589793 0 1.5707963267948966">
          <joint name="jaco_joint_3" axis="0 0 1" range="0.33161255787892263 5.951572749300664"/>
          <geom type="capsule" fromto="0 0 -0.0098 0 0.2073 -0.0098" size="0.035" mass="0.60"/>
          <geom type="cylinder" fromto="0 0 0.01 0 0 -0.05" size="0.04" mass="0.08"/>

          <body name="jaco_link_4" pos="0 0 -0.0098" euler="1.5707963267948966 0 0">
            <joint name="jaco_joint_4" class="jaco_wrist" axis="0 0 1"
                   range="-6.283185307179586 6.283185307179586"/>
            <geom type="capsule" fromto="0 0 -0.2073 0 0.03705 -0.2714725323703269" size="0.032"
                  mass="0.43"/>

            <body name="jaco_link_5" pos="0 0 -0.2500816549469513"
                  euler="1.0471975511965976 0 -3.141592653589793">
              <joint name="jaco_joint_5" class="jaco_wrist" axis="0 0 1"
                     range="-6.283185307179586 6.283185307179586"/>
              <geom type="capsule" fromto="0 0 -0.04278165494695126 0 0.03705 -0.10695413736737816"
                    size="0.032" mass="0.43"/>

              <body name="jaco_link_6" pos="0 0 -0.08556330989390253" euler="1.0471975511965976 0 0">
                <joint name="jaco_joint_6" class="jaco_wrist" axis="0 0 1"
                       range="-6.283185307179586 6.283185307179586"/>
                <geom type="cylinder" fromto="0 0 -0.04278165494695126 0 0 -0.1577816549469513"
                      size="0.038" mass="0.45"/>

                <!-- The hand frame is DH frame 6: origin at Kinova's end-effector
                     point (the grip centre between the fingers), z pointing out. -->
                <body name="jaco_hand" pos="0 0 -0.20278165494695127" euler="3.141592653589793 0 0">
                  <site name="grip_centre" pos="0 0 0" size="0.006" rgba="0 0.8 0 0.6" group="3"/>
                  <geom name="jaco_palm" type="cylinder" fromto="0 0 -0.075 0 0 -0.045" size="0.045"
                        material="jaco_ring" mass="0.25"/>
                  <!-- Fingers: hinges 0.035 m off the axis at the palm, splayed
                       30 deg open at q = 0; q > 0 closes. The thumb faces the
                       two fingers. -->
                  <body name="jaco_finger_1" pos="0.035 0 -0.05" quat="0.965925826 0 0.258819045 0"
                        childclass="jaco_finger">
                    <joint name="jaco_finger_1" axis="0 -1 0"/>
                    <geom type="capsule" fromto="0 0 0 0 0 0.05" size="0.009" mass="0.012"/>
                    <geom type="capsule" fromto="0 0 0.05 -0.02 0 0.0846" size="0.009" mass="0.008"/>
                  </body>
                  <body name="jaco_finger_2" pos="-0.030311 0.0175 -0.05"
                        quat="0.25 -0.25 0.066987298 0.933012702" childclass="jaco_finger">
                    <joint name="jaco_finger_2" axis="0 -1 0"/>
                    <geom type="capsule" fromto="0 0 0 0 0 0.05" size="0.009" mass="0.012"/>
                    <geom type="capsule" fromto="0 0 0.05 -0.02 0 0.0846" size="0.009" mass="0.008"/>
                  </body>
                  <body name="jaco_finger_3" pos="-0.030311 -0.0175 -0.05"
                        quat="-0.25 -0.25 -0.066987298 0.933012702" childclass="jaco_finger">
                    <joint name="jaco_finger_3" axis="0 -1 0"/>
                    <geom type="capsule" fromto="0 0 0 0 0 0.05" size="0.009" mass="0.012"/>
                    <geom type="capsule" fromto="0 0 0.05 -0.02 0 0.0846" size="0.009" mass="0.008"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </body>
</mujoco>
