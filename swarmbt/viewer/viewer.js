// The swarmbt viewer: one recorded world, drawn on a canvas, from the JSON document embedded in the
// page (<script id="swarmbt-data">). Nothing is fetched: the arrays are inflated with the browser's own
// DecompressionStream. The layout of the data is described in swarmbt/viewer/encode.py.

const STATUS = ["INVALID", "SUCCESS", "FAILURE", "RUNNING"];
const SYMBOL = ["-", "✓", "✕", "*"]; // py_trees' own status symbols
const TYPES = { int8: Int8Array, uint8: Uint8Array, int16: Int16Array, uint16: Uint16Array,
  int32: Int32Array, uint32: Uint32Array, float32: Float32Array, float64: Float64Array };
const SIZE = 720;    // canvas side, CSS pixels; it shows doc.world.shown, the square around the arena's box

async function inflate(base64) {
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
  return new Response(stream).arrayBuffer();
}

// A packed array as {at(frame, robot, k)}: stored robot by robot, differences summed back up.
async function unpack(packed) {
  const values = new TYPES[packed.dtype](await inflate(packed.data));
  const [frames, robots = 1, ...rest] = packed.shape;
  const inner = rest.reduce((a, b) => a * b, 1);
  if (packed.delta) {
    for (let r = 0; r < robots; r++) {
      for (let i = (r * frames + 1) * inner; i < (r + 1) * frames * inner; i++) values[i] += values[i - inner];
    }
  }
  return { frames, inner, at: (f, r = 0, k = 0) => values[(r * frames + f) * inner + k] };
}

async function load() {
  const doc = JSON.parse(document.getElementById("swarmbt-data").textContent);
  const names = ["steps", "x", "y", "heading", "ticked", "status"];
  const arrays = await Promise.all(names.map((n) => unpack(doc[n])));
  names.forEach((n, i) => { doc[n] = arrays[i]; });
  const keys = Object.keys(doc.blackboard);
  const columns = await Promise.all(keys.map((k) => unpack(doc.blackboard[k])));
  doc.blackboard = Object.fromEntries(keys.map((k, i) => [k, columns[i]]));
  doc.frames = doc.steps.frames;
  // the pairs heard at each frame's step: frame f's are entries start[f] .. start[f + 1] of a and b
  const [count, a, b] = await Promise.all([doc.links.count, doc.links.a, doc.links.b].map(unpack));
  const start = [0];
  for (let f = 0; f < doc.frames; f++) start.push(start[f] + count.at(f));
  doc.links = { start, a, b };
  return doc;
}

function el(tag, attrs = {}, text = "") {
  const node = document.createElement(tag);
  Object.entries(attrs).forEach(([k, v]) => node.setAttribute(k, v));
  if (text) node.textContent = text;
  return node;
}

class Viewer {
  constructor(doc) {
    this.doc = doc;
    this.frame = 0;
    this.selected = null;
    this.playing = false;
    this.canvas = document.getElementById("arena");
    const ratio = window.devicePixelRatio || 1;
    this.canvas.width = SIZE * ratio;
    this.canvas.height = SIZE * ratio;
    this.canvas.style.width = this.canvas.style.height = `${SIZE}px`;
    this.ctx = this.canvas.getContext("2d");
    this.ctx.scale(ratio, ratio);
    const shown = doc.world.shown;
    this.scale = SIZE / 2 / shown.half;
    this.centre = [shown.x, shown.y];
    this.canvas.dataset.scale = String(this.scale);
    this.canvas.dataset.centre = `${shown.x},${shown.y}`;
    this.drawnLinks = [];
    this.bindControls();
    this.legend();
    this.show(0);
    this.openAt(window.location.hash);
    window.addEventListener("hashchange", () => this.openAt(window.location.hash));
  }

  // The frame whose step is the latest at or before `step` (frames are every K steps).
  frameOf(step) {
    let best = 0;
    for (let f = 0; f < this.doc.frames; f++) if (this.doc.steps.at(f) <= step) best = f;
    return best;
  }

  // `#step=K&robot=R` (either part alone too) opens the page at that step with that robot chosen,
  // so a link can point someone at the moment that matters.
  openAt(hash) {
    const params = new URLSearchParams(String(hash || "").replace(/^#/, ""));
    const robot = Number.parseInt(params.get("robot") ?? "", 10);
    if (Number.isInteger(robot) && robot >= 0 && robot < this.doc.robots) this.selected = robot;
    const step = Number.parseInt(params.get("step") ?? "", 10);
    if (Number.isInteger(step)) this.show(this.frameOf(step));
    else this.show(this.frame);
  }

  toCanvas(x, y) {
    return [SIZE / 2 + (x - this.centre[0]) * this.scale, SIZE / 2 - (y - this.centre[1]) * this.scale];
  }

  // The pairs [i, j] (i < j) of robots where one heard the other at frame f's step.
  heardLinks(f) {
    const { start, a, b } = this.doc.links;
    const out = [];
    for (let k = start[f]; k < start[f + 1]; k++) out.push([a.at(k), b.at(k)]);
    return out;
  }

  // What each swatch of the legend means, in the colours the canvas draws with.
  legend() {
    const { doc } = this;
    const c = doc.colors;
    const list = document.getElementById("legend");
    const item = (label, style, shape = "") => {
      const swatch = el("span", { class: `swatch ${shape}`.trim(), style });
      const li = el("li", { "data-label": label });
      li.append(swatch, el("span", {}, label));
      list.append(li);
    };
    for (const name of doc.phases) item(`phase: ${name}`, `background:${c.phase[name]}`);
    for (const name of doc.roles) item(`role: ${name} (ring)`, `border:3px solid ${c.role[name]};background:#fff`);
    item("puller (black ring)", `border:2px solid ${c.puller}`);
    item("carrying food (dot)", `background:${c.food};transform:scale(0.6)`);
    item("heading (tick)", `background:${c.heading}`, "line");
    item("link heard this step", `background:${c.link}`, "line");
    item("nest", `background:${c.nest};border:1px solid ${c.nest_edge}`);
    item("food", `background:${c.food};border:1px solid ${c.food_edge}`);
    if (doc.world.food.some((s) => s.appears > 0)) item("food to come (dashed)", `border:1px dashed ${c.food_edge}`);
    if (doc.world.obstacles.length) item("obstacle", `background:${c.obstacle};border:1px solid ${c.wall}`, "square");
    item("arena wall", `background:${c.wall}`, "line");
    item("selected robot (dashed ring)", `border:1px dashed ${c.label}`);
  }

  position(f, r) {
    const u = this.doc.position_unit;
    return [this.doc.x.at(f, r) * u, this.doc.y.at(f, r) * u];
  }

  value(key, f, r) { return this.doc.blackboard[key].at(f, r); }

  bindControls() {
    const $ = (id) => document.getElementById(id);
    this.slider = $("frame");
    this.slider.max = String(this.doc.frames - 1);
    this.slider.addEventListener("input", () => this.show(Number(this.slider.value)));
    $("back").addEventListener("click", () => this.show(this.frame - 1));
    $("forward").addEventListener("click", () => this.show(this.frame + 1));
    this.playButton = $("play");
    this.playButton.addEventListener("click", () => (this.playing ? this.pause() : this.play()));
    this.speed = $("speed");
    this.links = $("links");
    this.signal = $("signal");
    for (const g of this.doc.gradients) this.signal.append(el("option", { value: g }, g));
    for (const input of [this.links, this.signal]) input.addEventListener("change", () => this.draw());
    this.canvas.addEventListener("click", (event) => {
      const box = this.canvas.getBoundingClientRect();
      this.select(this.robotAt(event.clientX - box.left, event.clientY - box.top));
    });
  }

  robotAt(px, py) {
    let best = null;
    let bestDistance = Math.max(this.radius() + 3, 8);
    for (let r = 0; r < this.doc.robots; r++) {
      const [cx, cy] = this.toCanvas(...this.position(this.frame, r));
      const d = Math.hypot(cx - px, cy - py);
      if (d < bestDistance) { best = r; bestDistance = d; }
    }
    return best;
  }

  radius() { return Math.max(this.doc.world.body_radius * this.scale, 4); }

  play() {
    this.playing = true;
    this.playButton.textContent = "⏸ pause";
    let last = performance.now();
    let owed = 0;
    const tick = (now) => {
      if (!this.playing) return;
      owed += ((now - last) / 1000) * Number(this.speed.value);
      last = now;
      if (owed >= 1) {
        const next = this.frame + Math.floor(owed);
        owed -= Math.floor(owed);
        if (next >= this.doc.frames - 1) { this.show(this.doc.frames - 1); this.pause(); return; }
        this.show(next);
      }
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  pause() { this.playing = false; this.playButton.textContent = "▶ play"; }

  show(f) {
    this.frame = Math.min(Math.max(f, 0), this.doc.frames - 1);
    this.slider.value = String(this.frame);
    this.draw();
    this.describe();
  }

  select(robot) { this.selected = robot; this.draw(); this.describe(); }

  draw() {
    const { ctx, doc, frame: f } = this;
    const w = doc.world;
    const c = doc.colors;
    ctx.fillStyle = c.outside;
    ctx.fillRect(0, 0, SIZE, SIZE);
    const disc = (x, y, r, fill, stroke, width = 1) => {
      const [cx, cy] = this.toCanvas(x, y);
      ctx.beginPath();
      ctx.arc(cx, cy, r, 0, 2 * Math.PI);
      if (fill) { ctx.fillStyle = fill; ctx.fill(); }
      if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = width; ctx.stroke(); }
    };
    const outline = (points) => {
      ctx.beginPath();
      points.forEach(([x, y], k) => (k ? ctx.lineTo(...this.toCanvas(x, y)) : ctx.moveTo(...this.toCanvas(x, y))));
      ctx.closePath();
    };
    if (w.arena.kind === "circle") disc(0, 0, w.arena.radius * this.scale, c.arena, c.wall, 2);
    else {
      outline(w.arena.corners);
      ctx.fillStyle = c.arena; ctx.fill();
      ctx.strokeStyle = c.wall; ctx.lineWidth = 2; ctx.stroke();
    }
    for (const o of w.obstacles) {
      if (o.kind === "circle") { disc(o.at[0], o.at[1], o.radius * this.scale, c.obstacle, c.wall, 1); continue; }
      if (o.kind === "polygon") {
        outline(o.points);
        ctx.fillStyle = c.obstacle; ctx.fill();
        ctx.strokeStyle = c.wall; ctx.lineWidth = 1; ctx.stroke();
        continue;
      }
      // a segment: a wall of its thickness with round ends, edged in the wall's colour
      const [a, b] = o.points.map(([x, y]) => this.toCanvas(x, y));
      ctx.lineCap = "round";
      for (const [width, colour] of [[o.thickness * this.scale + 2, c.wall], [o.thickness * this.scale, c.obstacle]]) {
        ctx.strokeStyle = colour; ctx.lineWidth = Math.max(width, 1);
        ctx.beginPath(); ctx.moveTo(...a); ctx.lineTo(...b); ctx.stroke();
      }
      ctx.lineCap = "butt";
    }
    disc(w.nest.x, w.nest.y, w.nest.radius * this.scale, c.nest, c.nest_edge);
    const step = doc.steps.at(f);
    for (const s of w.food) {
      const r = Math.max(s.radius * this.scale, 3);
      if (step >= s.appears) disc(s.x, s.y, r, c.food, c.food_edge);
      else { ctx.setLineDash([3, 2]); disc(s.x, s.y, r, null, c.food_edge, 1); ctx.setLineDash([]); }
    }
    const n = doc.robots;
    const at = [...Array(n).keys()].map((r) => this.position(f, r));
    const role = (r) => this.value("role", f, r);
    this.drawnLinks = [];
    if (this.links.value !== "none") {
      const beacon = doc.roles.indexOf("beacon");
      ctx.strokeStyle = c.link;
      ctx.lineWidth = 1;
      for (const [i, j] of this.heardLinks(f)) {
        if (this.links.value === "beacons" && (role(i) !== beacon || role(j) !== beacon)) continue;
        this.drawnLinks.push([i, j]);
        ctx.beginPath();
        ctx.moveTo(...this.toCanvas(...at[i]));
        ctx.lineTo(...this.toCanvas(...at[j]));
        ctx.stroke();
      }
    }
    const rad = this.radius();
    for (let r = 0; r < n; r++) {
      const [x, y] = at[r];
      const phase = this.value("phase", f, r);
      const [cx, cy] = this.toCanvas(x, y);
      const turn = (doc.heading.at(f, r) / 256) * 2 * Math.PI;
      ctx.strokeStyle = c.heading;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.moveTo(cx + Math.cos(turn) * (rad + 1), cy - Math.sin(turn) * (rad + 1));
      ctx.lineTo(cx + Math.cos(turn) * (rad + 5), cy - Math.sin(turn) * (rad + 5));
      ctx.stroke();
      if (this.value("puller", f, r)) disc(x, y, rad + 2.5, null, c.puller, 1.5);
      disc(x, y, rad - 1, c.phase[doc.phases[phase]], c.role[doc.roles[role(r)]], 2);
      if (this.value("carrying", f, r)) disc(x, y, Math.max(rad / 3, 1.5), c.food, null);
      if (r === this.selected) {
        ctx.setLineDash([3, 2]);
        disc(x, y, rad + 5, null, c.label, 1);
        ctx.setLineDash([]);
      }
      if (this.signal.value) {
        const v = this.value(this.signal.value, f, r);
        if (v) { ctx.fillStyle = c.label; ctx.font = "10px sans-serif"; ctx.fillText(String(v), cx + rad + 2, cy - rad); }
      }
    }
  }

  // A blackboard value as the panel shows it: phases and roles by name, floods raised or clear.
  named(key, v) {
    const { doc } = this;
    if (key === "phase" && doc.phases[v] !== undefined) return doc.phases[v];
    if (key === "role" && doc.roles[v] !== undefined) return doc.roles[v];
    if (doc.floods.includes(key)) return v ? "raised" : "clear";
    return Number.isInteger(v) ? String(v) : Number.isNaN(v) ? "—" : v.toPrecision(4);
  }

  describe() {
    const { doc, frame: f } = this;
    const step = doc.steps.at(f);
    const counts = (key, names) => {
      const out = names.map(() => 0);
      for (let r = 0; r < doc.robots; r++) out[this.value(key, f, r)] += 1;
      return names.map((name, i) => `${name} ${out[i]}`).join(" · ");
    };
    document.getElementById("caption").textContent =
      `${doc.scenario} · seed ${doc.seed} · step ${step} — roles: ${counts("role", doc.roles)} — phases: ${counts("phase", doc.phases)}`;
    const panel = document.getElementById("robot");
    panel.replaceChildren();
    const r = this.selected;
    if (r === null) { panel.append(el("p", { class: "hint" }, "Click a robot to see its blackboard and its tree.")); return; }
    const phase = doc.phases[this.value("phase", f, r)];
    panel.append(el("h2", {}, `robot ${r} · step ${step} · ${phase} · ${doc.roles[this.value("role", f, r)]}`));
    const table = el("table", { class: "blackboard" });
    for (const key of Object.keys(doc.blackboard)) {
      const v = this.value(key, f, r);
      const shown = this.named(key, v);
      const row = el("tr");
      row.append(el("td", {}, key), el("td", {}, shown));
      table.append(row);
    }
    panel.append(table);
    const ticked = doc.ticked.at(f, r);
    if (ticked < 0) { panel.append(el("p", { class: "hint" }, "step 0: no tree has ticked yet")); return; }
    const tree = doc.trees[ticked];
    panel.append(el("h3", {}, `tree ${tree.name} (phase ${doc.phases[ticked]})`));
    const list = el("pre", { class: "tree" });
    tree.nodes.forEach((node, k) => {
      const s = doc.status.at(f, r, k);
      const line = el("span", { class: STATUS[s].toLowerCase(), title: node.path },
        `${"    ".repeat(node.depth)}${node.name} [${SYMBOL[s]}]\n`);
      list.append(line);
    });
    panel.append(list);
  }
}

load().then((doc) => { window.swarmbtViewer = new Viewer(doc); document.body.dataset.ready = "true"; });
