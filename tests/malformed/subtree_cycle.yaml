# expect-line: 6
# expect: subtree cycle
# needs: nodes
extends: base/tiny.yaml
trees:
  search: {subtree: loop}
  loop: {subtree: search}
