name: sweeper_two_sources
description: >-
  the sweeper alone with two finite sources at different bearings: once the first source the line
  finds is empty, does the line sweep on to the second? (docs/calibration-sweeper.md)
extends: ../sweeper.yaml
steps: 20000
stop: {after_found: null, food_gone: true}
world:
  food:
    - {distance: 2.0, bearing: 0.0, units: 10}
    - {distance: 2.0, bearing: 2.5, units: 10}
