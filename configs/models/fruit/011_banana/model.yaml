id: 011_banana
category: fruit
name: banana
colour: yellow
shape: elongated
symmetric: false
size: {length: 0.10792842134833336, width: 0.17832991480827332, height: 0.03646514215506613}
box_centre: [0, 0, 0.01774253125768155]
source: 8 rendered views beside a checkerboard
built_from_views: 8
