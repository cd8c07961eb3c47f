# Sidecar of justin.urdf: what URDF cannot express.
name: justin
urdf: justin.urdf
# q4 = g(q): keeps the shoulder plate level (q4 = -(q2 + q3)).
passive_joints:
  - joint: torso_4
    offset: 0.0
    terms: {torso_2: -1.0, torso_3: -1.0}
# Limits of torso_2 over torso_1, rows [torso_1, lower, upper], radians.
variable_limits:
  - joint: torso_2
    depends_on: torso_1
    table:
      - [-3.0, -0.2, 0.6]
      - [-1.5, -0.4, 1.0]
      - [0.0, -0.5, 1.4]
      - [1.5, -0.4, 1.0]
      - [3.0, -0.2, 0.6]
# S-R-S arms solved in closed form, and their TCP frames.
arms:
  - name: right
    joints: [right_arm_joint_1, right_arm_joint_2, right_arm_joint_3, right_arm_joint_4,
             right_arm_joint_5, right_arm_joint_6, right_arm_joint_7]
    tcp: right_arm_tcp
  - name: left
    joints: [left_arm_joint_1, left_arm_joint_2, left_arm_joint_3, left_arm_joint_4,
             left_arm_joint_5, left_arm_joint_6, left_arm_joint_7]
    tcp: left_arm_tcp
