# A sweep small enough for tests: 2 grid points x 6 seeds of a 6-robot random walk, 200 steps.
name: tiny
scenarios: [../../../scenarios/random_walk.yaml]
seeds: 6
steps: 200
grid:
  swarm.robots: [6]
  world.food.distance: [0.5, 1.0]
