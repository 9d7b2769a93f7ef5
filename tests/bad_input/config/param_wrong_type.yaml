version: 1
plugins:
  speech: {plugin: text, params: {echo: maybe}}
