"""The shipped tree library: one YAML tree per file, named by its file stem.

Scenarios name these trees in ``phases.<phase>.tree`` or as ``subtree:`` references; a tree of the
same name declared inline under a scenario's ``trees:`` takes precedence.
"""
