# sortcell rule base: the sorting rules users gave (topic tree: object -> destination)
version: 1
rules:
  - id: 1
    text: "Place all red apples in the left basket."
    language: en
    object: {name: apple, colour: red, size: ~, quantity: all}
    destination: {name: basket, location: left}
  - id: 2
    text: "把两个大桃子放到右边的筐里。"
    language: zh
    object: {name: peach, colour: ~, size: big, quantity: 2}
    destination: {name: ~, location: right}
