version: 1
cell:
  arm: arm/no_such_arm.urdf
plugins:
  speech: {plugin: text}
