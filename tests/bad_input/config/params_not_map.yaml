version: 1
plugins:
  rule_matcher: {plugin: topic-tree, params: [persist]}
