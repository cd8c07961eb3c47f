# Sidecar of lwr.urdf: one Justin-like arm on a fixed base.
name: lwr
urdf: lwr.urdf
arms:
  - name: arm
    joints: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6, joint_7]
    tcp: tcp
