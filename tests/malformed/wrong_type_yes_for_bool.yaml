# expect-line: 5
# expect: expected true or false, got the text 'yes'
extends: base/tiny.yaml
signals:
  nest_gradient: {gradient: {source: at_nest, sources_relay_only: yes}}
