# expect-line: 10
# expect: unknown flood 'giveup'
extends: base/tiny.yaml
phases:
  search:
    tree: search
    switch:
      - to: rest
        when:
          any: [{in_phase_for: 100}, {flood: giveup}]
