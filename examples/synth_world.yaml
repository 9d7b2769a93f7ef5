# A world spec for `sortcell synth --world` and `sortcell run --world`:
# the paper's scene (red apples among other fruit) plus a distractor.
seed: 7
objects:
  - {name: apple, colour: red, count: 2}
  - {name: apple, colour: green}
  - {name: apple, colour: red, size: small}
  - {name: carambola, size: big}
  - {name: banana}
  - {name: orange, pose: {x: 0.70, y: 0.0, z: 0.0, yaw: 0}}
  - {name: can, colour: orange}
destinations:
  - {name: basket, location: left}
  - {name: basket, location: right}
