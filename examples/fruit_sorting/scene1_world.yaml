# Scene 1, primary rule definition: two kinds of fruit, rules given in the dialogue.
seed: 11
objects:
  - {name: apple, colour: red, count: 3}
  - {name: apple, colour: green, count: 2}
destinations:
  - {name: basket, location: left}
  - {name: basket, location: right}
