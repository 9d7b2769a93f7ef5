rules:
  - id: 1
    object: {name: apple}
    destination: {location: left}
