# expect-line: 9
# expect: exactly one of signal, flood
extends: base/tiny.yaml
phases:
  search:
    tree: search
    switch:
      - to: rest
        when: {flood: give_up, in_phase_for: 3}
