# Scene 2, a new kind of object: bananas join the apples. The rules of scene 1
# sort the apples; the cell asks where the bananas go.
seed: 12
objects:
  - {name: apple, colour: red, count: 2}
  - {name: apple, colour: green, count: 1}
  - {name: banana, count: 2}
destinations:
  - {name: basket, location: left}
  - {name: basket, location: right}
