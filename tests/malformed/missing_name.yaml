# expect-line: 3
# expect: missing required key 'name'
phases:
  initial: search
  search: {tree: search}
trees:
  search: hold_position
