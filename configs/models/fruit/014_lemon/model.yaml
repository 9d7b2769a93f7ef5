id: 014_lemon
category: fruit
name: lemon
colour: yellow
shape: ellipsoid
symmetric: true
size: {length: 0.060584383085370064, width: 0.05915835406631231, height: 0.0529435224016197}
box_centre: [-0.010592709295451641, 0.021688793320208788, 0.026276665594195947]
