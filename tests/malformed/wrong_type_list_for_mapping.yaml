# expect-line: 4
# expect: world: expected a mapping, got a list
extends: base/tiny.yaml
world: [1, 2]
