version: 1
cell:
  table: {min: [a, b, c], max: [0.85, 0.45, 0.0]}
plugins:
  speech: {plugin: text}
