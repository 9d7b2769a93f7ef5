id: carambola
category: fruit
name: carambola
colour: yellow
shape: star
symmetric: true
size: {length: 0.10969119518995285, width: 0.060550155118107796, height: 0.058013604564621346}
box_centre: [-2.6699155569076538e-05, 8.088815957307816e-05, 0.029028087117694668]
size_classes:
  small: [0, 0.09872207567095757]
  big: [0.12066031470894814, 10]
