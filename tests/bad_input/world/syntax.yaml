# Unclosed flow map.
objects:
  - {name: apple, colour: red, count: 1
destinations: []
