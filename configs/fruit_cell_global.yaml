# The default cell with the `global` recogniser selected explicitly (segment first,
# then one global description per cluster; docs/recognition.md). Otherwise as fruit_cell.yaml:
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
  recogniser:
    plugin: global
    params:
      models: models/fruit
      descriptor: none       # none, vfh, cvfh or esf (none: size and colour decide; docs/recognition.md)
      icp: all               # fit every model to its cluster by ICP (asymmetric: banana, pear only)
  speech: {plugin: text}
  rule_matcher: {plugin: topic-tree}
  language: {plugin: robot-language}
  joint_bus: {plugin: simulator}
