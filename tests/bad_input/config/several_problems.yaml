# Every problem is reported in one run; the first is the earliest checked.
version: 1
colour: red
cell:
  viewpoint: sideways
plugins:
  speech: {plugin: text, params: {echo: 3}}
