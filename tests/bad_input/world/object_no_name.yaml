# An object without a name.
objects:
  - {colour: red, count: 2}
destinations:
  - {name: basket, location: left}
