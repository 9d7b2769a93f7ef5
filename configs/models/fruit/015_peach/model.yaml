id: 015_peach
category: fruit
name: peach
colour: orange
shape: sphere
symmetric: true
size: {length: 0.06206727214157581, width: 0.06261228211224079, height: 0.05860372821916826}
box_centre: [-0.014247938059270382, 0.005617036484181881, 0.029137565739802085]
