id: 011_banana
category: fruit
name: banana
colour: yellow
shape: elongated
symmetric: false
size: {length: 0.10864507406949997, width: 0.17823363095521927, height: 0.03654596908017993}
box_centre: [0.011357057839632034, -0.007310647517442703, 0.018042445415630937]
