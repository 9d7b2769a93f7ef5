version: 1
rules:
  - id: 1
    object: {name: apple}
    destination: {location: left}
  - id: 1
    object: {name: pear}
    destination: {location: right}
