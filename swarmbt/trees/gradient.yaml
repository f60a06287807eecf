# The gradient algorithm (paper 3.1): every robot is a beacon or a walker.
selector:
  - subtree: beacon
  - subtree: walker
