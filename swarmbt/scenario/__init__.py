"""Scenario files: the format (``model``), loading with positions and ``extends`` (``loader``),
and the cross-reference checks that run after the format is valid (``checks``)."""
