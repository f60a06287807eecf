# expect-line: 3
# expect: cycle of base files: 
extends: extends_self.yaml
