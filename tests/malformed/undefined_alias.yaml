# expect-line: 4
# expect: undefined alias
extends: base/tiny.yaml
description: *nowhere
