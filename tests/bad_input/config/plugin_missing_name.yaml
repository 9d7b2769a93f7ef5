version: 1
plugins:
  speech: {params: {echo: true}}
