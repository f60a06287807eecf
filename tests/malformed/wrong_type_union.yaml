# expect-line: 5
# expect: world.food.bearing: expected a number or 'random', got the text 'north'
extends: base/tiny.yaml
world:
  food: {bearing: north}
