# expect-line: 6
# expect: phases.search: missing required key 'tree'
name: case
phases:
  initial: search
  search:
    tre: search
