# expect-line: 5
# expect: relay 'beacons' is not a role
extends: base/tiny.yaml
signals:
  nest_gradient: {gradient: {source: at_nest, relay: beacons}}
