# expect-line: 6
# expect: unknown gradient source 'at_nst'
# expect: (did you mean 'at_nest'?)
extends: base/tiny.yaml
signals:
  nest_gradient: {gradient: {source: [carrying, at_nst]}}
