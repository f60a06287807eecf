# expect-line: 5
# expect: built-in blackboard key
extends: base/tiny.yaml
signals:
  carrying: {flood: {}}
