id: 017_orange
category: fruit
name: orange
colour: orange
shape: sphere
symmetric: true
size: {length: 0.07213901914656162, width: 0.07391790673136711, height: 0.07136823690962046}
box_centre: [-0.006954479031264782, -0.018385285511612892, 0.03539348911726847]
