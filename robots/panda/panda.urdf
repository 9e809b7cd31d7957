<?xml version="1.0"?>
<!--
  Franka Emika Panda, 7-DoF arm, written for armplan from published facts:
  - Kinematics: Franka Control Interface documentation, "Robot and interface
    specifications", Denavit-Hartenberg parameters (Craig's convention):
      joint  a (m)     d (m)   alpha (rad)
        1    0         0.333    0
        2    0         0       -pi/2
        3    0         0.316    pi/2
        4    0.0825    0        pi/2
        5   -0.0825    0.384   -pi/2
        6    0         0        pi/2
        7    0.088     0        pi/2
      flange 0         0.107    0
    expressed as URDF joint origins (frame i = DH frame i).
  - Joint limits (position rad, velocity rad/s, torque N m): same document,
    "Limits for Panda".
  - The hand sits on the flange rotated -pi/4 about z (Franka Hand datasheet);
    both fingers are folded into the hand's collision boxes, fully open.
  Collision geometry: boxes and cylinders chosen so that every vertex of the
  vendor collision meshes (franka_description) lies inside them; checked by
  tests/robot_shipped.rs.
-->
<robot name="panda">
  <link name="panda_link0">
    <collision><origin xyz="-0.0413 0 0.07" rpy="0 0 0"/><geometry><box size="0.227 0.191 0.141"/></geometry></collision>
    <visual><origin xyz="-0.0413 0 0.07" rpy="0 0 0"/><geometry><box size="0.227 0.191 0.141"/></geometry></visual>
  </link>
  <link name="panda_link1">
    <collision><origin xyz="0 0 -0.0965" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.193"/></geometry></collision>
    <visual><origin xyz="0 0 -0.0965" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.193"/></geometry></visual>
    <collision><origin xyz="0 -0.037 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.187"/></geometry></collision>
    <visual><origin xyz="0 -0.037 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.187"/></geometry></visual>
  </link>
  <link name="panda_link2">
    <collision><origin xyz="0 0 0.037" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.187"/></geometry></collision>
    <visual><origin xyz="0 0 0.037" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.187"/></geometry></visual>
    <collision><origin xyz="0 -0.0975 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.195"/></geometry></collision>
    <visual><origin xyz="0 -0.0975 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.195"/></geometry></visual>
  </link>
  <link name="panda_link3">
    <collision><origin xyz="0 0 -0.03275" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.1785"/></geometry></collision>
    <visual><origin xyz="0 0 -0.03275" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.1785"/></geometry></visual>
    <collision><origin xyz="0.0825 0.02775 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.1685"/></geometry></collision>
    <visual><origin xyz="0.0825 0.02775 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.1685"/></geometry></visual>
  </link>
  <link name="panda_link4">
    <collision><origin xyz="0 0 0.02775" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.1685"/></geometry></collision>
    <visual><origin xyz="0 0 0.02775" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.1685"/></geometry></visual>
    <collision><origin xyz="-0.0825 0.03425 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.1815"/></geometry></collision>
    <visual><origin xyz="-0.0825 0.03425 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.1815"/></geometry></visual>
  </link>
  <link name="panda_link5">
    <collision><origin xyz="0 0 -0.1065" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.319"/></geometry></collision>
    <visual><origin xyz="0 0 -0.1065" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.319"/></geometry></visual>
    <collision><origin xyz="0 0.03725 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.1875"/></geometry></collision>
    <visual><origin xyz="0 0.03725 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.1875"/></geometry></visual>
    <collision><origin xyz="0 0.046 -0.16" rpy="0 0 0"/><geometry><box size="0.104 0.092 0.2"/></geometry></collision>
    <visual><origin xyz="0 0.046 -0.16" rpy="0 0 0"/><geometry><box size="0.104 0.092 0.2"/></geometry></visual>
  </link>
  <link name="panda_link6">
    <collision><origin xyz="0 0 0.006" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.102"/></geometry></collision>
    <visual><origin xyz="0 0 0.006" rpy="0 0 0"/><geometry><cylinder radius="0.0565" length="0.102"/></geometry></visual>
    <collision><origin xyz="0.088 0.0155 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.135"/></geometry></collision>
    <visual><origin xyz="0.088 0.0155 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0565" length="0.135"/></geometry></visual>
  </link>
  <link name="panda_link7">
    <collision><origin xyz="0.0187 0.0187 0.0795" rpy="0 0 0"/><geometry><box size="0.127 0.127 0.057"/></geometry></collision>
    <visual><origin xyz="0.0187 0.0187 0.0795" rpy="0 0 0"/><geometry><box size="0.127 0.127 0.057"/></geometry></visual>
  </link>
  <link name="panda_link8"/>
  <link name="panda_hand">
    <collision><origin xyz="0 -0.0018 0.0201" rpy="0 0 0"/><geometry><box size="0.0652 0.2064 0.092"/></geometry></collision>
    <visual><origin xyz="0 -0.0018 0.0201" rpy="0 0 0"/><geometry><box size="0.0652 0.2064 0.092"/></geometry></visual>
    <collision><origin xyz="0 0 0.0853" rpy="0 0 0"/><geometry><box size="0.022 0.1328 0.0538"/></geometry></collision>
    <visual><origin xyz="0 0 0.0853" rpy="0 0 0"/><geometry><box size="0.022 0.1328 0.0538"/></geometry></visual>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/><child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/><child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/><child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/><child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/><child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/><child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/><child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/><child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
</robot>
