# expect-file: extends_cycle_b.yaml
# expect-line: 5
# expect: cycle of base files: 
extends: extends_cycle_b.yaml
name: a
