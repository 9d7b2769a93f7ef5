version: 1
cell:
  slots:
    left: [0.35, 0.65, 0.0]
    up: [0.35, 0.0, 0.5]
plugins:
  speech: {plugin: text}
