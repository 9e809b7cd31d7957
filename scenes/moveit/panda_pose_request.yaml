# moveit_msgs/MotionPlanRequest for the Panda arm with a pose goal: the hand
# must reach a 5 mm ball (position_constraints, a SPHERE primitive) with its
# orientation within 0.01 rad about each axis (orientation_constraints).
# The pose is the hand's at the goal of scenes/panda_table.toml's query
# over_the_box; plan it with
#   armplan plan scenes/panda_table.toml --request scenes/moveit/panda_pose_request.yaml
# No group_name: the scene's default chain (panda_link0 to panda_hand) is planned.
allowed_planning_time: 5
num_planning_attempts: 1
start_state:
  joint_state:
    name: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
    position: [-0.7, 0.6, 0.0, -1.6, 0.0, 2.2, 0.785]
goal_constraints:
  - position_constraints:
      - header: {frame_id: panda_link0}
        link_name: panda_hand
        target_point_offset: {x: 0, y: 0, z: 0}
        constraint_region:
          primitives:
            - {type: 2, dimensions: [0.005]}
          primitive_poses:
            - position: {x: 0.530442, y: 0.446785, z: 0.280940}
              orientation: {x: 0, y: 0, z: 0, w: 1}
        weight: 1
    orientation_constraints:
      - header: {frame_id: panda_link0}
        link_name: panda_hand
        orientation: {x: 0.939304, y: 0.343085, z: 0.0, w: 0.0}
        absolute_x_axis_tolerance: 0.01
        absolute_y_axis_tolerance: 0.01
        absolute_z_axis_tolerance: 0.01
        weight: 1
