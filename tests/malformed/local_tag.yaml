# expect-line: 4
# expect: tag '!env' is not allowed
extends: base/tiny.yaml
description: !env HOME
