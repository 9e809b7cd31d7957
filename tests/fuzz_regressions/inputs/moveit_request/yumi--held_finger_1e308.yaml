# moveit_msgs/MotionPlanRequest for group both_arms (14 joints). The start
# state names all 18 joints of the robot, as MoveIt writes it: the four
# gripper joints (two of them mimic joints) are outside the group and hold
# these values while the arms move.
group_name: both_arms
allowed_planning_time: 5
num_planning_attempts: 1
num_planning_attempts: 1
start_state:
  joint_state:
    name: [yumi_joint_1_r, yumi_joint_2_r, yumi_joint_7_r, yumi_joint_3_r, yumi_joint_4_r, yumi_joint_5_r, yumi_joint_6_r, yumi_joint_1_l, yumi_joint_2_l, yumi_joint_7_l, yumi_joint_3_l, yumi_joint_4_l, yumi_joint_5_l, yumi_joint_6_l, gripper_r_joint, gripper_r_joint_m, gripper_l_joint, gripper_l_joint_m]
    position: [1.377, -1.687, -0.95, -0.803, -2.854, -0.715, -0.531, -2.171, -1.777, -0.448, -0.297, -1.513, 0.387, -0.421, 1e308, 0.0, 0.0, 0.0]
goal_constraints:
  - joint_constraints:
      - {joint_name: yumi_joint_1_l, position: -2.515, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_2_l, position: -1.71, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_7_l, position: 0.04, mimic: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_3_l, position: 0.295, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_4_l, position: -2.359, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_5_l, position: 1.125, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_6_l, position: -1.257, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_1_r, position: 2.336, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_2_r, position: -1.015, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_7_r, position: -1.277, tolerance_above: 1e4, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_3_r, position: -1.036, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_4_r, position: -2.527, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_5_r, position: -1.192, tolerance_above: -9223372036854775808, tolerance_below: 0.001, weight: 1}
      - {joint_name: yumi_joint_6_r, position: -0.723, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
