# MoveIt dump of scenes/yumi_shelf.toml (the same shelf and table), as a
# moveit_msgs/PlanningScene: plan it with
#   armplan plan --robot ../shared/robots/robowflex_resources/yumi/urdf/yumi.urdf \
#     --srdf ../shared/robots/robowflex_resources/yumi/config/yumi.srdf \
#     --spheres robots/yumi/yumi.spheres.toml \
#     scenes/moveit/yumi_shelf_scene.yaml --request scenes/moveit/yumi_shelf_request.yaml
robot_state:
  joint_state:
    name: [yumi_joint_1_r, yumi_joint_2_r, yumi_joint_7_r, yumi_joint_3_r, yumi_joint_4_r, yumi_joint_5_r, yumi_joint_6_r, yumi_joint_1_l, yumi_joint_2_l, yumi_joint_7_l, yumi_joint_3_l, yumi_joint_4_l, yumi_joint_5_l, yumi_joint_6_l, gripper_r_joint, gripper_r_joint_m, gripper_l_joint, gripper_l_joint_m]
    position: [1.377, -1.687, -0.95, -0.803, -2.854, -0.715, -0.531, -2.171, -1.777, -0.448, -0.297, -1.513, 0.387, -0.421, 0.0, 0.0, 0.0, 0.0]
robot_model_name: yumi
name: yumi_shelf
world:
  collision_objects:
    - id: table
      primitives:
        - type: box
          dimensions: [0.8, 1.4, 0.04]
      primitive_poses:
        - position: [0.6, 0.0, -0.02]
          orientation: [0, 0, 0, 1]
    - id: shelf_back
      primitives:
        - type: box
          dimensions: [0.02, 1.1, 0.7]
      primitive_poses:
        - position: [0.82, 0.0, 0.35]
          orientation: [0, 0, 0, 1]
    - id: shelf_top
      primitives:
        - type: box
          dimensions: [0.3, 1.1, 0.02]
      primitive_poses:
        - position: [0.67, 0.0, 0.7]
          orientation: [0, 0, 0, 1]
    - id: shelf_board
      primitives:
        - type: box
          dimensions: [0.3, 1.1, 0.02]
      primitive_poses:
        - position: [0.67, 0.0, 0.12]
          orientation: [0, 0, 0, 1]
    - id: shelf_divider
      primitives:
        - type: box
          dimensions: [0.3, 0.02, 0.58]
      primitive_poses:
        - position: [0.67, 0.0, 0.41]
          orientation: [0, 0, 0, 1]
    - id: shelf_left
      primitives:
        - type: box
          dimensions: [0.3, 0.02, 0.7]
      primitive_poses:
        - position: [0.67, 0.55, 0.35]
          orientation: [0, 0, 0, 1]
    - id: shelf_right
      primitives:
        - type: box
          dimensions: [0.3, 0.02, 0.7]
      primitive_poses:
        - position: [0.67, -0.55, 0.35]
          orientation: [0, 0, 0, 1]
