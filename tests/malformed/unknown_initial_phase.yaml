# expect-line: 5
# expect: initial phase 'serch' is not a phase (phases: search, rest) (did you mean 'search'?)
extends: base/tiny.yaml
phases:
  initial: serch
