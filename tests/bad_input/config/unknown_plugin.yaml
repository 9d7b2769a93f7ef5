version: 1
plugins:
  speech: {plugin: text}
  recogniser: {plugin: no_such_recogniser}
