version: 1
plugins:
  recogniser: {plugin: text}   # a SpeechIO in the recogniser's role
