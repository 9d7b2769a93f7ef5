# configs/program_cell.yaml with the arm on CANopen CiA 402 drives (socketcan bus).
# The drives are simulated over a socketpair, on the kernel's simulated clock:
# the whole protocol (NMT, SDO, PDO, heartbeats, EMCY) runs, as on real drives.
#   sortcell program run --config configs/program_cell_can.yaml examples/programs/pick_place.rl
version: 1
cell:
  name: WUSTER
  language: en
  viewpoint: robot
  table: {min: [0.25, -0.45, 0.0], max: [0.85, 0.45, 0.0]}
  slots:
    left: [0.35, 0.65, 0.0]
    right: [0.35, -0.65, 0.0]
    back: [-0.45, 0.0, 0.0]
    front: [0.95, 0.0, 0.0]
  arm: arm/sortcell_arm.urdf
  home: [0.30, 0.0, 0.60]
  safe_height: 0.30
  world: worlds/paper.yaml
  limits:
    accelerations: [2.0, 2.0, 2.0, 4.0, 4.0, 4.0]   # rad/s^2, joint_1 .. joint_6
    tool_speed: 1.0                                 # m/s
plugins:
  rule_matcher: {plugin: topic-tree}
  language: {plugin: robot-language}
  joint_bus:
    plugin: socketcan
    params:
      transport: socketpair
      joints:
        - {name: joint_1, node_id: 1, counts_per_radian: 2086077}
        - {name: joint_2, node_id: 2, counts_per_radian: 2086077}
        - {name: joint_3, node_id: 3, counts_per_radian: 2086077}
        - {name: joint_4, node_id: 4, counts_per_radian: 1043038}
        - {name: joint_5, node_id: 5, counts_per_radian: 1043038}
        - {name: joint_6, node_id: 6, counts_per_radian: 1043038}
      gripper: {node_id: 7, output_bit: 16, time: 0.4}
      estop_frame: "010#01"
