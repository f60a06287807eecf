# expect-line: 3
# expect: did you mean 'tiny.yaml'?
extends: base/tiny.yml
