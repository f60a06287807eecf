# expect-line: 3
# expect: mapping values are not allowed
name: case: tiny
