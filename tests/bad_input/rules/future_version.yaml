# written by a newer sortcell
version: 2
rules:
  - id: 1
    text: "Put all red apples in the left basket."
    object: {name: apple, colour: red, quantity: all}
    destination: {name: basket, location: left}
    priority: 3
