version: 1
cell:
  slots:
    left: [0.35, 0.65]
plugins:
  speech: {plugin: text}
