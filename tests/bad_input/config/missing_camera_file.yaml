version: 1
cell:
  camera: camera/no_such_camera.yaml
plugins:
  speech: {plugin: text}
