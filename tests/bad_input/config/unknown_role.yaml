version: 1
plugins:
  speech: {plugin: text}
  gripper: {plugin: simulator}   # not a role
