# expect-line: 8
# expect: has no parameter 'probability'
# needs: nodes
extends: base/tiny.yaml
trees:
  search:
    sequence:
      - chance: {probability: 0.5}
      - random_walk
