version: 1
revision: 3
objects:
  - id: 1
    name: apple
    pose: [0.5, 0.0
