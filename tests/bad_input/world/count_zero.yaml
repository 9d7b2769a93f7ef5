# A count of zero.
objects:
  - {name: apple, colour: red, count: 0}
destinations:
  - {name: basket, location: left}
