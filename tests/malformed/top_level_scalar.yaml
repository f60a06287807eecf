# expect-line: 3
# expect: top level must be a mapping
just some text
