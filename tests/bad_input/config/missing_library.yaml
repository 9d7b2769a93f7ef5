version: 1
plugins:
  speech: {plugin: text, library: lib/libsortcell_text.so}
