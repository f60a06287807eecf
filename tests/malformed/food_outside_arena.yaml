# expect-line: 4
# expect: lies outside the arena
extends: base/tiny.yaml
world:
  food: {distance: 30.0}
