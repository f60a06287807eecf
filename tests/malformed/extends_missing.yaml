# expect-line: 3
# expect: base file 'no_such_base.yaml'
extends: no_such_base.yaml
name: case
