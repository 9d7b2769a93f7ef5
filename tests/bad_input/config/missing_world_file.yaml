version: 1
cell:
  world: worlds/no_such_world.yaml
plugins:
  speech: {plugin: text}
