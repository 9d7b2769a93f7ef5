version: 1
rules:
  - id: 1
    object: {name: apple}
    destination: {location: upstairs}
