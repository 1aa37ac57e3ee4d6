<?xml version="1.0"?>
<!--
  Franka Emika Panda arm, kinematics only (no inertias, meshes or collision shapes).

  Written by hand for redress from Franka's published data: Franka Control Interface
  (FCI) documentation, "Robot and interface specifications": the modified (Craig)
  Denavit-Hartenberg table and the joint position and velocity limits.

    joint   a (m)     d (m)   alpha (rad)   q_min (rad)  q_max (rad)  dq_max (rad/s)
    J1      0         0.333    0            -2.8973       2.8973       2.1750
    J2      0         0       -pi/2         -1.7628       1.7628       2.1750
    J3      0         0.316    pi/2         -2.8973       2.8973       2.1750
    J4      0.0825    0        pi/2         -3.0718      -0.0698       2.1750
    J5     -0.0825    0.384   -pi/2         -2.8973       2.8973       2.6100
    J6      0         0        pi/2         -0.0175       3.7525       2.6100
    J7      0.088     0        pi/2         -2.8973       2.8973       2.6100
    flange  0         0.107    0            (fixed)

  Effort limits: 87 N·m for J1-J4 and 12 N·m for J5-J7 (same specification page).

  Modified DH: T_i = RotX(alpha_i) TransX(a_i) RotZ(theta_i) TransZ(d_i), with each row's
  a and alpha applied before that row's joint. RotZ and TransZ commute, and URDF applies
  a joint's origin before its rotation about the joint axis (z here), so each joint's
  origin is RotX(alpha) TransX(a) TransZ(d):
    xyz = (a, -sin(alpha) d, cos(alpha) d),  rpy = (alpha, 0, 0),  axis = (0 0 1).
  Terms like cos(pi/2) d are written as exact zeros.

  The tool centre point is not part of this file: the tool offset is a parameter in code
  (hal::kinematics::Chain::with_tool), so one URDF serves every end effector.
-->
<robot name="panda">
  <link name="panda_link0"/>
  <link name="panda_link1"/>
  <link name="panda_link2"/>
  <link name="panda_link3"/>
  <link name="panda_link4"/>
  <link name="panda_link5"/>
  <link name="panda_link6"/>
  <link name="panda_link7"/>
  <!-- The mounting flange: where a hand or tool is bolted on. -->
  <link name="panda_link8"/>

  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.1750"/>
  </joint>

  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.1750"/>
  </joint>

  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.1750"/>
  </joint>

  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.1750"/>
  </joint>

  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.6100"/>
  </joint>

  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.6100"/>
  </joint>

  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.6100"/>
  </joint>

  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
</robot>
