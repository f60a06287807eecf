# expect-line: 10
# expect: unknown tree node 'randm_walk'
# expect: did you mean 'random_walk'?
# needs: nodes
extends: base/tiny.yaml
trees:
  search:
    selector:
      - sequence: [at_food, drop_food]
      - randm_walk
