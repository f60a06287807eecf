# expect-line: 6
# expect: phases.search: expected a mapping, got the text 'search'
name: case
phases:
  initial: search
  search: search
