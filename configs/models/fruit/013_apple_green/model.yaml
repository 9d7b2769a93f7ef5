id: 013_apple_green
category: fruit
name: apple
colour: green
shape: sphere
symmetric: true
size: {length: 0.07538478448987007, width: 0.07481621205806732, height: 0.07182283728616312}
box_centre: [0.0008470546454191208, -0.0037704631686210632, 0.03554968521348201]
size_classes:
  small: [0, 0.06784630604088307]
  big: [0.08292326293885709, 10]
