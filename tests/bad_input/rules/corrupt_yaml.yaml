# sortcell rule base
version: 1
rules:
  - id: 1
    object: {name: apple, colour: red
    destination: {location: left}
