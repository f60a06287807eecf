# expect-line: 6
# expect: nest_gradiant
# needs: nodes
extends: base/tiny.yaml
trees:
  search: {signal_nonzero: {signal: nest_gradiant}}
