id: 014_lemon
category: fruit
name: lemon
colour: yellow
shape: ellipsoid
symmetric: true
size: {length: 0.05947589688003063, width: 0.05881956219673157, height: 0.052802066784352064}
box_centre: [0, 0, 0.025937194237485528]
source: 8 rendered views beside a checkerboard
built_from_views: 8
