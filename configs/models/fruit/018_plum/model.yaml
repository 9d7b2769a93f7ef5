id: 018_plum
category: fruit
name: plum
colour: purple
shape: sphere
symmetric: true
size: {length: 0.05678529851138592, width: 0.05440381169319153, height: 0.05260064560570754}
box_centre: [0, 0, 0.02584479322831612]
source: 8 rendered views beside a checkerboard
built_from_views: 8
