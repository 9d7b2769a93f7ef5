# sortcell rule base: the sorting rules users gave (topic tree: object -> destination)
version: 1
rules:
  - id: 1
    text: "Put all bananas in the right basket."
    language: en
    object: {name: banana, colour: ~, size: ~, quantity: all}
    destination: {name: basket, location: right}
  - id: 2
    text: "Put the big lemon in the left basket."
    language: en
    object: {name: lemon, colour: ~, size: big, quantity: 1}
    destination: {name: basket, location: left}
