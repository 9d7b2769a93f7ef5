version: 1
plugins:
  speech: {plugin: text, params: {ecko: true}}
