# The paper's demonstration table: three red apples and two green apples,
# baskets to the left and right of the robot.
seed: 1
objects:
  - {name: apple, colour: red, count: 3}
  - {name: apple, colour: green, count: 2}
destinations:
  - {name: basket, location: left}
  - {name: basket, location: right}
