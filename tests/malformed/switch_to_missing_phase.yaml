# expect-line: 8
# expect: switch to unknown phase 'resting'
extends: base/tiny.yaml
phases:
  search:
    tree: search
    switch:
      - to: resting
        when: {flood: give_up}
