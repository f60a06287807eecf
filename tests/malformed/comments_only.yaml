# expect-line: 1
# expect: empty
# nothing but comments here
