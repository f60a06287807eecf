# expect-line: 4
# expect: alias bomb
extends: base/tiny.yaml
description: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol","lol"]
x_b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
x_c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
x_d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
x_e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]
x_f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]
x_g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
x_h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]
x_i: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h, *h]
