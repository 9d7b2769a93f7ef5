version: 1
cell:
  language: fr
plugins:
  speech: {plugin: text}
