# expect-line: 5
# expect: world.arena_radius: must be a finite number
extends: base/tiny.yaml
world:
  arena_radius: .inf
