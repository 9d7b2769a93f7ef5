# A flow list that is never closed.
version: 1
cell:
  name: WUSTER
  table: {min: [0.25, -0.45, 0.0], max: [0.85, 0.45, 0.0]
plugins:
  speech: {plugin: text}
