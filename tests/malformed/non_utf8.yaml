# expect-line: 4
# expect: not valid UTF-8
name: tiny
description: café au lait
