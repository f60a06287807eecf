# expect-line: 9
# expect: unknown key 'signl' (did you mean 'signal'?)
extends: base/tiny.yaml
phases:
  search:
    tree: search
    switch:
      - to: rest
        when: {signl: nest_gradient, zero_for: 3}
