id: 017_orange
category: fruit
name: orange
colour: orange
shape: sphere
symmetric: true
size: {length: 0.07271114736795425, width: 0.07466861605644226, height: 0.0710130805382505}
box_centre: [0, 0, 0.03496742871357128]
source: 8 rendered views beside a checkerboard
built_from_views: 8
