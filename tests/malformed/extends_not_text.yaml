# expect-line: 3
# expect: expected the path of a base file, got a list
extends: [base/tiny.yaml]
