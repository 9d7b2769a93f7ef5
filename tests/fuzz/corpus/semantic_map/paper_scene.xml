<?xml version="1.0"?>
<!-- The paper's scene (section "fruit sorting"): three red apples and two green
     apples on the table, baskets to the left and right of the robot. Robot frame
     of the default cell (configs/fruit_cell.yaml), metres. -->
<semantic_map frame="robot" stamp="0">
  <object id="1" category="fruit" name="apple" colour="red" shape="sphere"
          x="0.420" y="-0.150" z="0.037" qx="0" qy="0" qz="0" qw="1"
          length="0.075" width="0.075" height="0.074" confidence="0.93" model="013_apple"/>
  <object id="2" category="fruit" name="apple" colour="red" shape="sphere"
          x="0.560" y="0.120" z="0.037" qx="0" qy="0" qz="0.38" qw="0.92"
          length="0.075" width="0.075" height="0.074" confidence="0.91" model="013_apple"/>
  <object id="3" category="fruit" name="apple" colour="red" shape="sphere"
          x="0.700" y="-0.300" z="0.037" qx="0" qy="0" qz="0" qw="1"
          length="0.075" width="0.075" height="0.074" confidence="0.90" model="013_apple"/>
  <object id="4" category="fruit" name="apple" colour="green" shape="sphere"
          x="0.350" y="0.250" z="0.037" qx="0" qy="0" qz="0" qw="1"
          length="0.075" width="0.075" height="0.074" confidence="0.92" model="013_apple"/>
  <object id="5" category="fruit" name="apple" colour="green" shape="sphere"
          x="0.650" y="0.350" z="0.037" qx="0" qy="0" qz="0" qw="1"
          length="0.075" width="0.075" height="0.074" confidence="0.88" model="013_apple"/>
  <object id="6" category="container" name="basket" location="left" shape="box"
          x="0.350" y="0.650" z="0.060" qx="0" qy="0" qz="0" qw="1"
          length="0.300" width="0.220" height="0.120" confidence="1"/>
  <object id="7" category="container" name="basket" location="right" shape="box"
          x="0.350" y="-0.650" z="0.060" qx="0" qy="0" qz="0" qw="1"
          length="0.300" width="0.220" height="0.120" confidence="1"/>
</semantic_map>
