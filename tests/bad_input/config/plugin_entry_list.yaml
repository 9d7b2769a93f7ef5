version: 1
plugins:
  speech: [text]
