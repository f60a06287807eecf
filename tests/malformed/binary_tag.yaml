# expect-line: 4
# expect: tag '!!binary' is not allowed
extends: base/tiny.yaml
description: !!binary aGVsbG8=
