# The default cell with spoken commands: the paper's fruit-sorting cell, simulated. A Kinect v1-like
# camera renders the simulated table, the recogniser builds the semantic map,
# PocketSphinx speech in (espeak-ng out), the topic-tree rule matcher, the robot language, the simulated arm.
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
  recogniser: {plugin: global, params: {models: models/fruit}}
  speech:
    plugin: pocketsphinx
    params:
      extra_dictionary: speech/extra.dic   # carambola, starfruit ...
      voice_en: en-us
      voice_zh: cmn
  rule_matcher: {plugin: topic-tree}
  language: {plugin: robot-language}
  joint_bus: {plugin: simulator}
