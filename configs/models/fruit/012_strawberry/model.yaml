id: 012_strawberry
category: fruit
name: strawberry
colour: red
shape: cone
symmetric: true
size: {length: 0.04512645862996578, width: 0.04531658347696066, height: 0.04550774744711816}
box_centre: [-0.0008743451908230782, 0.01580233545973897, 0.02254086558241397]
