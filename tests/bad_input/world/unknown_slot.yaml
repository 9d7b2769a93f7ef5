# A destination in a slot the cell does not have.
objects:
  - {name: apple, colour: red, count: 1}
destinations:
  - {name: basket, location: upstairs}
