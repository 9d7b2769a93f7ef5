# A huge count.
objects:
  - {name: apple, count: 1000000}
