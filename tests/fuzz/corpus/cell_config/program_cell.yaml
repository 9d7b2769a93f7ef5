# The default cell's geometry, arm and simulated joints, without camera plugins:
# enough for `sortcell program check|compile|run|emit --map` (and its tests).
#   sortcell program emit --config configs/program_cell.yaml --map examples/maps/paper_scene.xml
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
plugins:
  rule_matcher: {plugin: topic-tree}
  language: {plugin: robot-language}
  joint_bus: {plugin: simulator}
