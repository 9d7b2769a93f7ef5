version: 1
rules:
  - id: first
    object: {name: apple}
    destination: {location: left}
