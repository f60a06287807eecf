# expect-line: 4
# expect: is not a valid name
extends: base/tiny.yaml
name: has spaces
