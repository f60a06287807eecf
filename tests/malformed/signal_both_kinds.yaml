# expect-line: 5
# expect: exactly one of
extends: base/tiny.yaml
signals:
  give_up: {flood: {}, gradient: {source: at_nest}}
