id: granny_apple
category: fruit
name: apple
colour: green
shape: sphere
symmetric: true
size: {length: 0.07607387751340866, width: 0.07502603530883789, height: 0.07155221083667129}
box_centre: [0, 0, 0.0352067009662278]
size_classes:
  small: [0, 0.0679]
  big: [0.083, 10]
source: 8 rendered views beside a checkerboard
built_from_views: 8
