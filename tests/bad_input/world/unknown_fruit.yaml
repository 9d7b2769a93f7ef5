# A model the library does not have.
objects:
  - {name: durian, count: 1}
destinations:
  - {name: basket, location: left}
