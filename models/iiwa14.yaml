# Sidecar of iiwa14.urdf: KUKA LBR iiwa 14 R820, TCP at the flange.
name: iiwa14
urdf: iiwa14.urdf
arms:
  - name: arm
    joints: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6, joint_7]
    tcp: flange
