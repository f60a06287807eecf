# expect-line: 10
# expect: unknown signal 'nest_gradiant'
# expect: did you mean 'nest_gradient'?
extends: base/tiny.yaml
phases:
  search:
    tree: search
    switch:
      - to: rest
        when: {signal: nest_gradiant, zero_for: 5}
