# expect-line: 9
# expect: 'give_up' is a flood
extends: base/tiny.yaml
phases:
  search:
    tree: search
    switch:
      - to: rest
        when: {signal: give_up, zero_for: 5}
