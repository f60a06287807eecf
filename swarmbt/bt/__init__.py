"""The behaviour-tree engine: node base class and registry, tree specs, and the two executors."""
