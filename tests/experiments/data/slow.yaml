# Units long enough (800 steps each) that a worker can be killed while it runs one.
name: slow
scenarios: [../../../scenarios/random_walk.yaml]
seeds: {start: 10, count: 4}
steps: 800
grid:
  swarm.robots: [6]
  world.food.distance: [2.0, 3.0]
