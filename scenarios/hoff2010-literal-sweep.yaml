# The evaluation of scenarios/hoff2010-sweep.yaml run on the paper as written (scenarios/literal/:
# every addition switched off, docs/ablation.md): the same grid, the same seeds, so each run pairs
# with the shipped one of its seed. Run it with `swarmbt reproduce hoff2010 --variant literal`.
name: hoff2010-literal
description: the literal gradient, sweeper and adaptive x food distance 1.0-4.75 m x 100 seeds (paper section 4, as written)
scenarios: [literal/gradient.yaml, literal/sweeper.yaml, literal/adaptive.yaml]
seeds: 100
grid:
  world.food.distance: [1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75]
