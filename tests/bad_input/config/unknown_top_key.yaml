version: 1
plugin:                 # a typo of 'plugins'
  speech: {plugin: text}
