# expect-file: extends_cycle_a.yaml
# expect-line: 4
# expect: cycle of base files: 
# (the other half of extends_cycle_a.yaml)
extends: extends_cycle_a.yaml
name: b
