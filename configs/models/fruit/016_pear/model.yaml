id: 016_pear
category: fruit
name: pear
colour: green
shape: pear
symmetric: false
size: {length: 0.06645845474849921, width: 0.10032054036855698, height: 0.06552889269369189}
box_centre: [-0.03330402522260556, 0.017951328307390213, 0.032601136357698124]
