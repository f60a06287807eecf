# expect-line: 5
# expect: duplicate key 'name' (first defined at line 4
extends: base/tiny.yaml
name: one
name: two
