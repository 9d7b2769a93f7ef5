version: 1
rules:
  - id: 1
    object: {name: apple, quantity: -2}
    destination: {location: left}
