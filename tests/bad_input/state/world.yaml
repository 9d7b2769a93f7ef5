# sortcell simulated world; rewritten after every change
version: 1
revision: 1
destinations:
  - {name: basket, location: left, position: [0.35, 0.65, 0]}
  - {name: basket, location: right, position: [0.35, -0.65, 0]}
objects:
  - id: 1
    name: apple
    colour: red
    size: ""
    model: 013_apple
    scale: 1
    where: table
    location: ""
    pose: [0.3444211089308409, -0.03728734927408682, 0.0003859999997075647, 0, 0, 0.5992374632616708, 0.800571335124933]
    picked_from: [0, 0, 0, 0, 0, 0, 1]
  - id: 2
    name: apple
    colour: red
    size: ""
    model: 013_apple
    scale: 1
    where: table
    location: ""
    pose: [0.4679196975482914, 0.09351216791192574, 0.0003859999997075647, 0, 0, 0.5122023741278366, 0.8588647902538604]
    picked_from: [0, 0, 0, 0, 0, 0, 1]
  - id: 3
    name: apple
    colour: red
    size: ""
    model: 013_apple
    scale: 1
    where: table
    location: ""
    pose: [0.721431846422989, 0.1939789489773765, 0.0003859999997075647, 0, 0, 0.5437368112646569, 0.8392557894204501]
    picked_from: [0, 0, 0, 0, 0, 0, 1]
  - id: 4
    name: apple
    colour: green
    size: ""
    model: 013_apple_green
    scale: 1
    where: table
    location: ""
    pose: [0.5006170714077222, -0.2954892706226211, 0.0003859999997075647, 0, 0, -0.35374270286487136, 0.9353427714853284]
    picked_from: [0, 0, 0, 0, 0, 0, 1]
  - id: 5
    name: apple
    colour: green
    size: ""
    model: 013_apple_green
    scale: 1
    where: table
    location: ""
    pose: [0.7175815928633511, -0.3683754986858609, 0.0003859999997075647, 0, 0, 0.19492261076855408, 0.9808186253386355]
    picked_from: [0, 0, 0, 0, 0, 0, 1]
