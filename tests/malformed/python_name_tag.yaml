# expect-line: 4
# expect: is not allowed
extends: base/tiny.yaml
description: !!python/name:os.system
