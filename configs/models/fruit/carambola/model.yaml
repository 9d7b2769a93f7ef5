id: carambola
category: fruit
name: carambola
colour: yellow
shape: star
symmetric: true
size: {length: 0.11043306440114975, width: 0.06264394521713257, height: 0.05732751154573634}
box_centre: [0, 0, 0.02813047412200831]
size_classes:
  small: [0, 0.099]
  big: [0.121, 10]
source: 8 rendered views beside a checkerboard
built_from_views: 8
