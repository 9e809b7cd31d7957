<?xml version="1.0"?>
<!--
  Universal Robots UR5, 6-DoF arm, written for armplan from published facts:
  - Kinematics: Universal Robots, "DH parameters for calculations of
    kinematics and dynamics" (UR5, standard DH):
      joint  d (m)      a (m)      alpha (rad)
        1    0.089159   0           pi/2
        2    0         -0.425       0
        3    0         -0.39225     0
        4    0.10915    0           pi/2
        5    0.09465    0          -pi/2
        6    0.0823     0           0
    Each link frame here is DH frame i-1 turned by theta_i, so joint i+1's
    origin is Tz(d_i) Tx(a_i) Rx(alpha_i) and tool0 is DH frame 6.
  - base_link is the ROS (REP-103) base frame: DH frame 0 ("base") turned by
    pi about z, as in ROS-Industrial's ur_description.
  - Limits: UR5 technical specification (working range +-360 deg, joint speed
    180 deg/s); the elbow is limited to +-180 deg as in ur_description, since
    beyond that the forearm meets the upper arm. Effort: 150 N m (base,
    shoulder, elbow), 28 N m (wrists), as in ur_description.
  Collision geometry: boxes and cylinders chosen so that every vertex of the
  vendor collision meshes (ur_description) lies inside them; checked by
  tests/robot_shipped.rs.
-->
<robot name="ur5">
  <link name="base_link">
    <collision><origin xyz="0 0 0.009" rpy="0 0 0"/><geometry><cylinder radius="0.0755" length="0.026"/></geometry></collision>
    <visual><origin xyz="0 0 0.009" rpy="0 0 0"/><geometry><cylinder radius="0.0755" length="0.026"/></geometry></visual>
    <collision><origin xyz="0 -0.09 0.009" rpy="0 0 0"/><geometry><box size="0.06 0.042 0.026"/></geometry></collision>
    <visual><origin xyz="0 -0.09 0.009" rpy="0 0 0"/><geometry><box size="0.06 0.042 0.026"/></geometry></visual>
  </link>
  <link name="base"/>
  <link name="shoulder_link">
    <collision><origin xyz="0 0 0.09075" rpy="0 0 0"/><geometry><cylinder radius="0.0605" length="0.1355"/></geometry></collision>
    <visual><origin xyz="0 0 0.09075" rpy="0 0 0"/><geometry><cylinder radius="0.0605" length="0.1355"/></geometry></visual>
    <collision><origin xyz="0 -0.0055 0.089159" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0605" length="0.132"/></geometry></collision>
    <visual><origin xyz="0 -0.0055 0.089159" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0605" length="0.132"/></geometry></visual>
  </link>
  <link name="upper_arm_link">
    <collision><origin xyz="0 0 0.13775" rpy="0 0 0"/><geometry><cylinder radius="0.0605" length="0.1355"/></geometry></collision>
    <visual><origin xyz="0 0 0.13775" rpy="0 0 0"/><geometry><cylinder radius="0.0605" length="0.1355"/></geometry></visual>
    <collision><origin xyz="-0.425 0 0.13775" rpy="0 0 0"/><geometry><cylinder radius="0.0605" length="0.1355"/></geometry></collision>
    <visual><origin xyz="-0.425 0 0.13775" rpy="0 0 0"/><geometry><cylinder radius="0.0605" length="0.1355"/></geometry></visual>
    <collision><origin xyz="-0.2125 0 0.1375" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0605" length="0.425"/></geometry></collision>
    <visual><origin xyz="-0.2125 0 0.1375" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0605" length="0.425"/></geometry></visual>
  </link>
  <link name="forearm_link">
    <collision><origin xyz="0 0 0.01475" rpy="0 0 0"/><geometry><cylinder radius="0.0595" length="0.1135"/></geometry></collision>
    <visual><origin xyz="0 0 0.01475" rpy="0 0 0"/><geometry><cylinder radius="0.0595" length="0.1135"/></geometry></visual>
    <collision><origin xyz="-0.39225 0 0.01475" rpy="0 0 0"/><geometry><cylinder radius="0.0595" length="0.1135"/></geometry></collision>
    <visual><origin xyz="-0.39225 0 0.01475" rpy="0 0 0"/><geometry><cylinder radius="0.0595" length="0.1135"/></geometry></visual>
    <collision><origin xyz="-0.196125 0 0.015" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0595" length="0.39225"/></geometry></collision>
    <visual><origin xyz="-0.196125 0 0.015" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0595" length="0.39225"/></geometry></visual>
  </link>
  <link name="wrist_1_link">
    <collision><origin xyz="0 0 0.10625" rpy="0 0 0"/><geometry><cylinder radius="0.0455" length="0.0865"/></geometry></collision>
    <visual><origin xyz="0 0 0.10625" rpy="0 0 0"/><geometry><cylinder radius="0.0455" length="0.0865"/></geometry></visual>
    <collision><origin xyz="0 0.005 0.10915" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0455" length="0.106"/></geometry></collision>
    <visual><origin xyz="0 0.005 0.10915" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0455" length="0.106"/></geometry></visual>
  </link>
  <link name="wrist_2_link">
    <collision><origin xyz="0 0 0.09125" rpy="0 0 0"/><geometry><cylinder radius="0.0455" length="0.0865"/></geometry></collision>
    <visual><origin xyz="0 0 0.09125" rpy="0 0 0"/><geometry><cylinder radius="0.0455" length="0.0865"/></geometry></visual>
    <collision><origin xyz="0 -0.005 0.09465" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0455" length="0.106"/></geometry></collision>
    <visual><origin xyz="0 -0.005 0.09465" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0455" length="0.106"/></geometry></visual>
  </link>
  <link name="wrist_3_link">
    <collision><origin xyz="0 0 0.06425" rpy="0 0 0"/><geometry><cylinder radius="0.0455" length="0.0365"/></geometry></collision>
    <visual><origin xyz="0 0 0.06425" rpy="0 0 0"/><geometry><cylinder radius="0.0455" length="0.0365"/></geometry></visual>
  </link>
  <link name="tool0"/>
  <joint name="base_link-base_fixed_joint" type="fixed"><parent link="base_link"/><child link="base"/><origin xyz="0 0 0" rpy="0 0 3.141592653589793"/></joint>
  <joint name="shoulder_pan_joint" type="revolute"><parent link="base"/><child link="shoulder_link"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/></joint>
  <joint name="shoulder_lift_joint" type="revolute"><parent link="shoulder_link"/><child link="upper_arm_link"/><origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/></joint>
  <joint name="elbow_joint" type="revolute"><parent link="upper_arm_link"/><child link="forearm_link"/><origin xyz="-0.425 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3.141592653589793" upper="3.141592653589793" velocity="3.141592653589793" effort="150"/></joint>
  <joint name="wrist_1_joint" type="revolute"><parent link="forearm_link"/><child link="wrist_1_link"/><origin xyz="-0.39225 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/></joint>
  <joint name="wrist_2_joint" type="revolute"><parent link="wrist_1_link"/><child link="wrist_2_link"/><origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/></joint>
  <joint name="wrist_3_joint" type="revolute"><parent link="wrist_2_link"/><child link="wrist_3_link"/><origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/></joint>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed"><parent link="wrist_3_link"/><child link="tool0"/><origin xyz="0 0 0.0823" rpy="0 0 0"/></joint>
</robot>
