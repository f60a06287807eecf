# expect-line: 4
# expect: tag '!!python/object/apply:os.system' is not allowed
extends: base/tiny.yaml
description: !!python/object/apply:os.system ["echo owned"]
