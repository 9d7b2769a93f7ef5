version: 2
plugins:
  speech: {plugin: text}
