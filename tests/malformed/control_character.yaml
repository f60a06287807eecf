# expect-line: 3
# expect: U+0007
name: bell
