version: one
plugins:
  speech: {plugin: text}
