# The default cell: the paper's fruit-sorting cell, simulated. A Kinect v1-like
# camera renders the simulated table, the recogniser builds the semantic map,
# text speech, the topic-tree rule matcher, the robot language, the simulated arm.
version: 1
cell:
  name: WUSTER
  language: en
  viewpoint: robot
  camera: camera/kinect_default.yaml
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
  scene_source: {plugin: synthetic}
  # global: chosen by measurement on datasets A-D (docs/recognition.md: 98.6-100 % accurate
  # at ~40 ms CPU per 7-fruit scene; cshot and fpfh were slower by far and less accurate).
  # configs/fruit_cell_cshot.yaml keeps the paper's choice.
  recogniser: {plugin: global, params: {models: models/fruit}}
  speech: {plugin: text, params: {echo: true}}
  rule_matcher: {plugin: topic-tree}
  language: {plugin: robot-language}
  joint_bus: {plugin: simulator}
