id: 018_plum
category: fruit
name: plum
colour: purple
shape: sphere
symmetric: true
size: {length: 0.05710165202617645, width: 0.05481951031833887, height: 0.05292835715226829}
box_centre: [-0.007793184369802475, 0.01947244582697749, 0.026206881389953196]
