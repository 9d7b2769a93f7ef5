version: 1
cell:
  safe_height: high
plugins:
  speech: {plugin: text}
