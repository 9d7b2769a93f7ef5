# Scene 3, automatic operation: a new batch, every object covered by the rules
# already in the rule base. The cell sorts without asking.
seed: 13
objects:
  - {name: apple, colour: red, count: 2}
  - {name: apple, colour: green, count: 2}
  - {name: banana, count: 1}
destinations:
  - {name: basket, location: left}
  - {name: basket, location: right}
