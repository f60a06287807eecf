# expect-line: 8
# expect: node 'chance' parameter p
# needs: nodes
extends: base/tiny.yaml
trees:
  search:
    sequence:
      - chance: {p: 2.5}
      - random_walk
