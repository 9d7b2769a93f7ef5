id: 012_strawberry
category: fruit
name: strawberry
colour: red
shape: cone
symmetric: true
size: {length: 0.044127561151981354, width: 0.0441230833530426, height: 0.04542189376661554}
box_centre: [0, 0, 0.022136418585432693]
source: 8 rendered views beside a checkerboard
built_from_views: 8
