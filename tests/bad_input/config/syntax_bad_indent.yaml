# The second role is indented deeper than the first.
version: 1
plugins:
  speech: {plugin: text}
    rule_matcher: {plugin: topic-tree}
