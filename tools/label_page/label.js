// The labelling page's logic: loads the image list and one image's rectangles from the server,
// lets the user draw, move, rotate, delete, negate and undo rectangles and accept proposals, and
// saves every change at once with the version it was loaded at (a 409 means another tab or
// program changed the files: the page says so and waits for a reload). Rectangles are four
// [x, y] corners in image pixels; the first edge (corner 0 -> 1) runs along the gripper opening.
"use strict";

const $ = (id) => document.getElementById(id);
const canvas = $("image");
const depthCanvas = $("depth");
const CLICK = 4;  // pixels a press may move and still be a click

const state = {
  images: [], index: -1, current: null, proposals: [], selected: -1, undo: [],
  press: null, edge: null, conflict: false, saving: false, pending: false,
  picture: new Image(), depth: new Image(), records: {},
};
window.labelState = state;  // for the browser test

function api(path, options) {
  return fetch(path, options).then(async (r) => {
    const body = await r.json().catch(() => ({}));
    if (!r.ok) { const e = new Error(body.error || r.statusText); e.status = r.status; throw e; }
    return body;
  });
}

function setStatus(text, error) {
  $("status").textContent = text;
  $("status").className = error ? "error" : "";
  document.body.dataset.status = text;
}

// ---- geometry ----
const sub = (a, b) => [a[0] - b[0], a[1] - b[1]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1]];
const mul = (a, s) => [a[0] * s, a[1] * s];
const len = (a) => Math.hypot(a[0], a[1]);
const centre = (c) => mul(c.reduce(add, [0, 0]), 0.25);

// The rectangle whose first edge runs from a to b, `jaw` wide, centred on the line a-b.
function fromEdge(a, b, jaw) {
  const d = sub(b, a), l = len(d) || 1;
  const n = mul([-d[1] / l, d[0] / l], jaw / 2);
  return [add(a, n), add(b, n), sub(b, n), sub(a, n)];
}

function inside(corners, p) {
  let sign = 0;
  for (let i = 0; i < 4; i++) {
    const a = corners[i], b = corners[(i + 1) % 4];
    const cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    if (cross !== 0) { if (sign && Math.sign(cross) !== sign) return false; sign = Math.sign(cross); }
  }
  return true;
}

function rotate(corners, angle) {
  const c = centre(corners), s = Math.sin(angle), k = Math.cos(angle);
  return corners.map((p) => { const d = sub(p, c); return [c[0] + k * d[0] + s * d[1], c[1] - s * d[0] + k * d[1]]; });
}

// ---- drawing ----
function drawRect(ctx, corners, colour, width, dashed) {
  ctx.save();
  ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.setLineDash(dashed ? [6, 4] : []);
  ctx.beginPath(); ctx.moveTo(...corners[0]);
  for (let i = 1; i < 4; i++) ctx.lineTo(...corners[i]);
  ctx.closePath(); ctx.stroke();
  // The jaws (edges 1-2 and 3-0) thicker: where the fingers close.
  ctx.lineWidth = width + 2; ctx.beginPath();
  ctx.moveTo(...corners[1]); ctx.lineTo(...corners[2]); ctx.moveTo(...corners[3]); ctx.lineTo(...corners[0]);
  ctx.stroke(); ctx.restore();
}

function drawOverlay(ctx, picture) {
  ctx.clearRect(0, 0, ctx.canvas.width, ctx.canvas.height);
  if (picture.complete && picture.naturalWidth) ctx.drawImage(picture, 0, 0);
  const cur = state.current;
  if (!cur) return;
  state.proposals.forEach((p, k) => {
    if (p.accepted) return;
    drawRect(ctx, p.corners, "#ffd000", 1, true);
    ctx.fillStyle = "#ffd000"; ctx.font = "bold 14px sans-serif";
    ctx.fillText(String(k + 1), ...add(centre(p.corners), [-4, 5]));
  });
  cur.rects.forEach((r, i) => drawRect(ctx, r.c, r.neg ? "#ff3030" : "#20e020", i === state.selected ? 3 : 1.5, false));
  if (state.edge) drawRect(ctx, fromEdge(state.edge.a, state.edge.b, state.edge.jaw), "#40c0ff", 1.5, false);
}

function redraw() {
  drawOverlay(canvas.getContext("2d"), state.picture);
  if (!depthCanvas.hidden) drawOverlay(depthCanvas.getContext("2d"), state.depth);
  updateStats();
}

// ---- proposals' counts: per image, accepted unchanged / corrected, rejected ----
function updateStats() {
  const cur = state.current;
  if (cur && state.proposals.length) {
    const accepted = cur.rects.filter((r) => r.proposal !== undefined);
    const positives = cur.rects.filter((r) => !r.neg).length;
    state.records[cur.name] = {
      unchanged: accepted.filter((r) => !r.modified).length,
      corrected: accepted.filter((r) => r.modified).length,
      // Proposals left unaccepted on an image the user labelled without them.
      rejected: positives > 0 ? state.proposals.filter((p) => !p.accepted).length : 0,
    };
  }
  const total = { unchanged: 0, corrected: 0, rejected: 0 };
  for (const r of Object.values(state.records)) for (const k in total) total[k] += r[k];
  for (const k in total) $("stat-" + k).textContent = total[k];
}

// ---- saving ----
function change(mutate) {
  if (state.conflict || !state.current) return;
  state.undo.push(JSON.stringify(state.current.rects));
  mutate(state.current.rects);
  redraw();
  save();
}

function save() {
  if (state.saving) { state.pending = true; return; }
  const cur = state.current;
  state.saving = true; state.pending = false;
  setStatus("saving…");
  const body = {
    version: cur.version,
    positives: cur.rects.filter((r) => !r.neg).map((r) => r.c),
    negatives: cur.rects.filter((r) => r.neg).map((r) => r.c),
  };
  api("/api/images/" + cur.name + "/labels", { method: "PUT", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) })
    .then((r) => {
      if (state.current !== cur) return;
      cur.version = r.version;
      const entry = state.images.find((e) => e.name === cur.name);
      if (entry) { entry.labelled = true; renderList(); }
      setStatus("saved");
    })
    .catch((e) => {
      if (e.status === 409) {
        state.conflict = true;
        $("banner").hidden = false;
        $("banner").textContent = "Not saved: the labels of " + cur.name + " were changed elsewhere " +
          "(another tab or program) since this page loaded them. Press r to reload them; the change " +
          "made here since is not kept.";
        setStatus("conflict: not saved", true);
      } else {
        setStatus("not saved: " + e.message, true);
      }
    })
    .finally(() => { state.saving = false; if (state.pending && !state.conflict) save(); });
}

// ---- loading ----
function renderList() {
  const list = $("list");
  list.textContent = "";
  state.images.forEach((e, i) => {
    const li = document.createElement("li");
    li.textContent = e.name + (e.peak !== undefined ? " (" + e.peak.toFixed(2) + ")" : "");
    if (e.labelled) li.classList.add("labelled");
    if (i === state.index) li.classList.add("current");
    li.onclick = () => open(i);
    list.appendChild(li);
  });
  const done = state.images.filter((e) => e.labelled).length;
  $("progress").textContent = done + " of " + state.images.length + " images labelled";
}

function loadList() {
  const order = $("order").value;
  setStatus("ordering…");
  return api("/api/images?order=" + order + "&seed=" + (new URLSearchParams(location.search).get("seed") || "1"))
    .then((r) => {
      const name = state.current && state.current.name;
      state.images = r.images;
      state.index = Math.max(0, state.images.findIndex((e) => e.name === name));
      renderList();
      setStatus(order === "uncertainty" ? "ordered by " + r.measure : "");
    })
    .catch((e) => setStatus(e.message, true));
}

function open(index) {
  if (index < 0 || index >= state.images.length) return;
  state.index = index;
  const name = state.images[index].name;
  setStatus("loading…");
  return api("/api/images/" + name).then((r) => {
    state.current = {
      name, version: r.version, width: r.width, height: r.height,
      rects: r.positives.map((c) => ({ c, neg: false })).concat(r.negatives.map((c) => ({ c, neg: true }))),
    };
    state.selected = -1; state.undo = []; state.edge = null; state.press = null; state.proposals = [];
    delete document.body.dataset.proposals;
    state.conflict = false; $("banner").hidden = true;
    for (const c of [canvas, depthCanvas]) { c.width = r.width; c.height = r.height; }
    depthCanvas.hidden = !r.has_depth;
    $("name").textContent = name + (r.dropped_nan ? " (" + r.dropped_nan + " NaN rectangles dropped)" : "");
    state.picture = new Image();
    state.picture.onload = redraw;
    state.picture.src = "/api/images/" + name + "/image";
    if (r.has_depth) { state.depth = new Image(); state.depth.onload = redraw; state.depth.src = "/api/images/" + name + "/depth"; }
    renderList();
    setStatus(r.labelled ? "loaded" : "unlabelled");
    if (state.withProposals)
      api("/api/images/" + name + "/proposals").then((p) => {
        if (state.current.name !== name) return;
        state.proposals = p.grasps.map((g) => ({ corners: g.corners, quality: g.quality }));
        if (p.unavailable) setStatus("no proposals: " + p.unavailable, true);
        document.body.dataset.proposals = name;  // the image whose proposals are shown
        redraw();
      }).catch((e) => setStatus("no proposals: " + e.message, true));
    redraw();
  }).catch((e) => setStatus(e.message, true));
}

function accept(k) {
  const p = state.proposals[k];
  if (!p || p.accepted) return;
  p.accepted = true;
  change((rects) => { rects.push({ c: p.corners, neg: false, proposal: k, modified: false }); state.selected = rects.length - 1; });
}

function modify(i, corners) {
  change((rects) => { rects[i] = Object.assign({}, rects[i], { c: corners, modified: rects[i].proposal !== undefined }); });
}

// ---- mouse ----
function point(e) {
  const box = e.target.getBoundingClientRect();
  return [(e.clientX - box.left) * e.target.width / box.width, (e.clientY - box.top) * e.target.height / box.height];
}

function onDown(e) {
  if (!state.current || state.conflict) return;
  const p = point(e);
  state.press = { start: p, last: p, moving: state.selected >= 0 && inside(state.current.rects[state.selected].c, p),
                  rotating: e.shiftKey, original: state.selected >= 0 ? state.current.rects[state.selected].c : null };
}

function onMove(e) {
  const p = point(e);
  const press = state.press;
  if (state.edge && !press) {  // choosing the jaw size
    const d = sub(state.edge.b, state.edge.a), l = len(d) || 1, q = sub(p, state.edge.a);
    state.edge.jaw = 2 * Math.abs((d[0] * q[1] - d[1] * q[0]) / l);
    redraw(); return;
  }
  if (!press) return;
  press.last = p;
  if (state.edge) { onMoveJaw(p); return; }
  if (len(sub(p, press.start)) < CLICK) return;
  if (press.moving) {
    const c = press.original;
    const moved = press.rotating
      ? rotate(c, Math.atan2(-(p[1] - centre(c)[1]), p[0] - centre(c)[0]) - Math.atan2(-(press.start[1] - centre(c)[1]), press.start[0] - centre(c)[0]))
      : c.map((q) => add(q, sub(p, press.start)));
    state.current.rects[state.selected] = Object.assign({}, state.current.rects[state.selected], { c: moved });
  } else {
    state.drag = { a: press.start, b: p };
    state.edge = null;
    redrawDrag();
    return;
  }
  redraw();
}

function onMoveJaw(p) {
  const d = sub(state.edge.b, state.edge.a), l = len(d) || 1, q = sub(p, state.edge.a);
  state.edge.jaw = 2 * Math.abs((d[0] * q[1] - d[1] * q[0]) / l);
  redraw();
}

function redrawDrag() {
  redraw();
  const ctx = canvas.getContext("2d");
  ctx.save(); ctx.strokeStyle = "#40c0ff"; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.moveTo(...state.drag.a); ctx.lineTo(...state.drag.b); ctx.stroke(); ctx.restore();
}

function onUp(e) {
  const press = state.press;
  state.press = null;
  if (!press) return;
  const p = point(e);
  if (state.edge) {  // the jaw is set: the rectangle is done
    const edge = state.edge, jaw = edge.jaw >= 2 ? edge.jaw : len(sub(edge.b, edge.a)) / 2;
    state.edge = null;
    change((rects) => { rects.push({ c: fromEdge(edge.a, edge.b, jaw), neg: false }); state.selected = rects.length - 1; });
    return;
  }
  if (state.drag) {  // the opening is drawn: now the jaw
    const drag = state.drag;
    state.drag = null;
    if (len(sub(drag.b, drag.a)) >= CLICK) { state.edge = { a: drag.a, b: drag.b, jaw: 0 }; onMoveJaw(p); }
    return;
  }
  if (press.moving && len(sub(p, press.start)) >= CLICK) {
    const moved = state.current.rects[state.selected].c;
    state.current.rects[state.selected].c = press.original;
    modify(state.selected, moved);
    return;
  }
  // A click: select a rectangle, else accept the proposal under it, else deselect.
  const hit = state.current.rects.findIndex((r) => inside(r.c, p));
  if (hit >= 0) { state.selected = hit; redraw(); return; }
  const k = state.proposals.findIndex((q) => !q.accepted && inside(q.corners, p));
  if (k >= 0) { accept(k); return; }
  state.selected = -1;
  redraw();
}

for (const c of [canvas, depthCanvas]) { c.addEventListener("mousedown", onDown); c.addEventListener("mousemove", onMove); }
window.addEventListener("mouseup", (e) => { if (e.target === canvas || e.target === depthCanvas) onUp(e); else state.press = null; });

// ---- keys ----
window.addEventListener("keydown", (e) => {
  if (e.target.tagName === "SELECT") return;
  const cur = state.current, i = state.selected;
  const key = e.key;
  if (key === "ArrowRight" || key === "PageDown") open(state.index + 1);
  else if (key === "ArrowLeft" || key === "PageUp") open(state.index - 1);
  else if (key === "r") open(state.index);
  else if (key === "Escape") { state.edge = null; state.drag = null; state.selected = -1; redraw(); }
  else if ((key === "z" && (e.ctrlKey || e.metaKey)) || key === "u") {
    if (state.undo.length && !state.conflict) {
      cur.rects = JSON.parse(state.undo.pop());
      state.selected = -1;
      for (const p of state.proposals) p.accepted = cur.rects.some((r) => r.proposal === state.proposals.indexOf(p));
      redraw(); save();
    }
  } else if (key === "Enter") accept(state.proposals.findIndex((p) => !p.accepted));
  else if (/^[1-9]$/.test(key)) accept(Number(key) - 1);
  else if (i >= 0 && (key === "Delete" || key === "Backspace")) {
    const gone = cur.rects[i];
    change((rects) => rects.splice(i, 1));
    if (gone.proposal !== undefined) state.proposals[gone.proposal].accepted = false;
    state.selected = -1; redraw();
  } else if (i >= 0 && key === "n") change((rects) => { rects[i] = Object.assign({}, rects[i], { neg: !rects[i].neg }); });
  else if (i >= 0 && (key === "q" || key === "e")) modify(i, rotate(cur.rects[i].c, (key === "q" ? 5 : -5) * Math.PI / 180));
  else return;
  e.preventDefault();
});

$("order").addEventListener("change", () => loadList().then(() => open(0)));

api("/api/info").then((info) => {
  $("folder").textContent = info.folder + " (" + info.images + " images)";
  state.withProposals = info.proposals;
  if (!info.proposals) $("order").querySelector("[value=uncertainty]").disabled = true;
  return loadList();
}).then(() => open(0)).catch((e) => setStatus(e.message, true));
