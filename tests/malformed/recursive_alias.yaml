# expect-line: 4
# expect: recursive structure
extends: base/tiny.yaml
description: &loop [1, *loop]
