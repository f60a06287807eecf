# expect-line: 4
# expect: one YAML document
extends: base/tiny.yaml
---
name: second
