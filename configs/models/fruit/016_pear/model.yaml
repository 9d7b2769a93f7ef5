id: 016_pear
category: fruit
name: pear
colour: green
shape: pear
symmetric: false
size: {length: 0.06652343591849785, width: 0.09889008104801178, height: 0.0652574023406487}
box_centre: [0, 0, 0.03228580848372076]
source: 8 rendered views beside a checkerboard
built_from_views: 8
