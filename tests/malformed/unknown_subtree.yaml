# expect-line: 7
# expect: unknown tree 'wanderer'
# needs: nodes
extends: base/tiny.yaml
trees:
  search:
    subtree: wanderer
