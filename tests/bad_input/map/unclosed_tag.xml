<?xml version="1.0"?>
<semantic_map frame="robot" stamp="0">
  <object id="1" category="fruit" name="apple" colour="red" shape="sphere"
          x="0.420" y="-0.150" z="0.037" qx="0" qy="0" qz="0" qw="1"
          length="0.075" width="0.075" height="0.074" confidence="0.93" model="013_apple"/>
  <object id="2" name="apple"
