# expect-line: 6
# expect: unknown tree 'serch'
extends: base/tiny.yaml
phases:
  search:
    tree: serch
