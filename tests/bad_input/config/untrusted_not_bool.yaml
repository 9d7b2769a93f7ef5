version: 1
allow_untrusted_plugins: sometimes
plugins:
  speech: {plugin: text}
