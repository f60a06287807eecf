# expect-line: 4
# expect: steps: must be at least 1, got 0
extends: base/tiny.yaml
steps: 0
