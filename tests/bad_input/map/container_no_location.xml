<?xml version="1.0"?>
<semantic_map frame="robot" stamp="0">
  <object id="1" category="fruit" name="apple" colour="red" x="0.4" y="-0.15" z="0.037" length="0.075" width="0.075" height="0.074"/>
  <object id="2" category="container" name="basket" x="0.35" y="0.65" z="0"/>
</semantic_map>
