version: 1
cell:
  name: WUSTER
  hieght: 0.3           # not a key of cell
plugins:
  speech: {plugin: text}
