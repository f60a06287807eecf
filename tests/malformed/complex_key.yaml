# expect-line: 4
# expect: mapping keys must be plain text
extends: base/tiny.yaml
? [a, b]
: 1
