# Big and small apples of both colours and carambolas (the renderer's 1.2 and 0.8 times
# the model) beside an apple of the model's size, for `sortcell synth --world` (no seed
# here: give --seed). docs/recognition.md, "Measured figures", scores 20 seeds of it.
objects:
  - {name: apple, colour: red, size: big}
  - {name: apple, colour: red, size: small}
  - {name: apple, colour: green, size: big}
  - {name: apple, colour: green, size: small}
  - {name: carambola, size: big}
  - {name: carambola, size: small}
  - {name: apple, colour: red}
destinations:
  - {name: basket, location: left}
  - {name: basket, location: right}
