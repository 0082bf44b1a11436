// The SPG studio page: a 3-D tabletop (three.js, vendored) to place blocks at lattice cells, and
// the calls of the studio's JSON API (/api/...) to save, learn and run (the agent of `spg do`).
// World frame as in SPG: metres, x right, y away from the camera, z up; the head starts at the
// cell centred on (0, 0).
import * as THREE from "three";
import { OrbitControls } from "/static/three/OrbitControls.js";

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

const $ = (id) => document.getElementById(id);
const canvas = $("view");
const statusLine = $("status");

function say(text, kind = "") {
  statusLine.textContent = text;
  statusLine.className = kind;
}

async function api(method, path, body) {
  const init = { method, headers: { "Content-Type": "application/json" } };
  if (body !== undefined) init.body = JSON.stringify(body);
  const res = await fetch(path, init);
  const data = await res.json();
  if (!res.ok) throw new Error(data.error || `${method} ${path}: HTTP ${res.status}`);
  return data;
}

const world = await api("GET", "/api/world");
const E = world.edge;
const GRID = 21; // cells across the lattice drawn around the head (odd: the head's cell is centred)

// ----- scene -----
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xdde3ea);
const camera = new THREE.PerspectiveCamera(world.camera.fov, 1.5, 0.01, 20);
camera.position.set(0.22, -0.6, 0.48);
const controls = new OrbitControls(camera, canvas);
controls.target.set(0, 0.04, 0);
controls.update();
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(0.4, -0.6, 1.0);
scene.add(sun);

const [hx, hy] = world.table_half;
const table = new THREE.Mesh(
  new THREE.BoxGeometry(2 * hx, 2 * hy, 0.02),
  new THREE.MeshLambertMaterial({ color: 0xb88f61 }),
);
table.position.set(0, 0, -0.01);
scene.add(table);
const grid = new THREE.GridHelper(GRID * E, GRID, 0x6b4e2e, 0x8a6a45);
grid.rotation.x = Math.PI / 2;
grid.position.z = 0.0005;
scene.add(grid);
const head = new THREE.Mesh(
  new THREE.PlaneGeometry(E * 0.96, E * 0.96),
  new THREE.MeshBasicMaterial({ color: 0xffd400, transparent: true, opacity: 0.55 }),
);
head.position.set(0, 0, 0.001);
scene.add(head);
const ghost = new THREE.Mesh(
  new THREE.BoxGeometry(E, E, E),
  new THREE.MeshBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.35 }),
);
ghost.visible = false;
scene.add(ghost);

function rgb(color) {
  const c = world.colors[color] || [0.5, 0.5, 0.5, 1];
  return new THREE.Color(c[0], c[1], c[2]);
}

const pipTexture = (() => {
  const cv = document.createElement("canvas");
  cv.width = cv.height = 64;
  const g = cv.getContext("2d");
  g.fillStyle = "#ffffff";
  g.fillRect(0, 0, 64, 64);
  g.fillStyle = "#222222";
  for (const [x, y] of [[16, 16], [48, 16], [32, 32], [16, 48], [48, 48]]) {
    g.beginPath();
    g.arc(x, y, 6, 0, 2 * Math.PI);
    g.fill();
  }
  return new THREE.CanvasTexture(cv);
})();

const edgeMaterial = new THREE.LineBasicMaterial({ color: 0x222222, transparent: true, opacity: 0.45 });

function blockMesh(color, shape) {
  const mat = new THREE.MeshLambertMaterial({ color: rgb(color), map: shape === "dice" ? pipTexture : null });
  const box = new THREE.BoxGeometry(E * 0.98, E * 0.98, E * 0.98);
  const mesh = new THREE.Mesh(box, mat);
  mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(box), edgeMaterial));
  if (shape === "lego") {
    const stud = new THREE.CylinderGeometry(E * 0.14, E * 0.14, E * 0.14, 16);
    for (const [sx, sy] of [[-1, -1], [-1, 1], [1, -1], [1, 1]]) {
      const s = new THREE.Mesh(stud, mat);
      s.rotation.x = Math.PI / 2;
      s.position.set(sx * E * 0.24, sy * E * 0.24, E * 0.55);
      mesh.add(s);
    }
  }
  return mesh;
}

// ----- building -----
const placements = []; // {cell: [x, y, z], color, shape, mesh}
const key = (c) => c.join(",");
const building = new THREE.Group();
scene.add(building);
const replay = new THREE.Group();
replay.visible = false;
scene.add(replay);
let dirty = true; // render only when something changed (software WebGL is slow)
const redraw = () => { dirty = true; };
controls.addEventListener("change", redraw);

for (const c of Object.keys(world.colors)) $("color").add(new Option(c, c));
for (const s of world.shapes) $("shape").add(new Option(s, s));

function cellCentre(cell) {
  return new THREE.Vector3(cell[0] * E, cell[1] * E, (cell[2] + 0.5) * E);
}

function updateCount() {
  $("count").textContent = `${placements.length} block${placements.length === 1 ? "" : "s"}`;
}

function refusal(cell) {
  const occupied = new Set(placements.map((p) => key(p.cell)));
  const x = cell[0] * E, y = cell[1] * E;
  if (Math.abs(x) > hx - E / 2 || Math.abs(y) > hy - E / 2) return "that cell leaves the table";
  if (cell[2] < 0) return "that cell is below the table top";
  if (occupied.has(key(cell))) return "that cell is taken";
  if (cell[2] > 0 && !occupied.has(key([cell[0], cell[1], cell[2] - 1]))) return "a block there would float";
  return "";
}

function place(cell) {
  const why = refusal(cell);
  if (why) {
    say(`not placed: ${why}`, "error");
    return false;
  }
  const color = $("color").value, shape = $("shape").value;
  const mesh = blockMesh(color, shape);
  mesh.position.copy(cellCentre(cell));
  mesh.userData.cell = cell;
  building.add(mesh);
  placements.push({ cell, color, shape, mesh });
  updateCount();
  redraw();
  say(`placed a ${color} ${shape} at cell [${cell.join(", ")}]`);
  return true;
}

$("undo").onclick = () => {
  const p = placements.pop();
  if (p) building.remove(p.mesh);
  updateCount();
  redraw();
};
$("clear").onclick = () => {
  for (const p of placements.splice(0)) building.remove(p.mesh);
  updateCount();
  redraw();
};

const raycaster = new THREE.Raycaster();
const pointer = new THREE.Vector2();

function cellUnder(event) {
  const r = canvas.getBoundingClientRect();
  pointer.set(((event.clientX - r.left) / r.width) * 2 - 1, -((event.clientY - r.top) / r.height) * 2 + 1);
  raycaster.setFromCamera(pointer, camera);
  const hits = raycaster.intersectObjects([...building.children, table], true).filter((h) => h.object.isMesh);
  if (!hits.length || replay.visible) return null;
  const hit = hits[0];
  let obj = hit.object;
  while (obj && !obj.userData.cell && obj !== table) obj = obj.parent;
  if (obj && obj.userData.cell) {
    const n = hit.face.normal.clone().transformDirection(hit.object.matrixWorld);
    const c = obj.userData.cell;
    return [c[0] + Math.round(n.x), c[1] + Math.round(n.y), c[2] + Math.round(n.z)];
  }
  return [Math.round(hit.point.x / E), Math.round(hit.point.y / E), 0];
}

let down = null;
canvas.addEventListener("pointerdown", (e) => { down = [e.clientX, e.clientY]; });
canvas.addEventListener("pointerup", (e) => {
  if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 5) return;
  const cell = cellUnder(e);
  if (cell) place(cell);
});
canvas.addEventListener("pointermove", (e) => {
  const cell = cellUnder(e);
  const show = !!cell && !refusal(cell);
  if (show !== ghost.visible || (show && !ghost.position.equals(cellCentre(cell)))) redraw();
  ghost.visible = show;
  if (show) ghost.position.copy(cellCentre(cell));
});

canvas.addEventListener("pointerleave", () => {
  if (ghost.visible) redraw();
  ghost.visible = false;
});

// ----- save, learn, run -----
function showDemos(data) {
  const ul = $("demos");
  ul.replaceChildren();
  for (const [concept, demos] of Object.entries(data.concepts)) {
    const li = document.createElement("li");
    li.textContent = `${concept}: ${demos.length} demonstration${demos.length === 1 ? "" : "s"} (${demos.map((d) => d.instruction).join("; ")})`;
    ul.appendChild(li);
  }
}

$("save").onclick = async () => {
  const instruction = $("instruction").value.trim();
  if (!placements.length) return say("place at least one block first", "error");
  if (!instruction) return say("type what you built (the instruction) first", "error");
  say("recording with physics …");
  try {
    const body = { instruction, placements: placements.map(({ cell, color, shape }) => ({ cell, color, shape })) };
    const out = await api("POST", "/api/demos", body);
    $("concept").value = out.concept;
    say(`saved ${out.path} (${out.demos} demonstration${out.demos === 1 ? "" : "s"} of ${out.concept})`, "ok");
    showDemos(await api("GET", "/api/demos"));
  } catch (err) {
    say(err.message, "error");
  }
};

$("learn").onclick = async () => {
  const concept = $("concept").value.trim();
  if (!concept) return say("name the concept to learn", "error");
  say(`learning ${concept} …`);
  try {
    const out = await api("POST", "/api/learn", { concept });
    $("program").textContent = out.source;
    say(`learned ${out.concept} from ${out.demos.length} demonstration(s), score ${out.score.toFixed(3)}`, "ok");
  } catch (err) {
    say(err.message, "error");
  }
};

function showBuilding(yes) {
  building.visible = yes;
  grid.visible = yes;
  head.visible = yes;
  replay.visible = !yes;
  ghost.visible = false;
  redraw();
}

$("back").onclick = () => showBuilding(true);

// The instruction as the agent read it, and every constraint re-checked on the final scene.
function showChecks(result) {
  $("understood").textContent = result ? `understood: ${result.understood}` : "";
  const ul = $("checks");
  ul.replaceChildren();
  for (const c of result ? result.checks : []) {
    const li = document.createElement("li");
    li.className = c.satisfied ? "ok" : "failed";
    li.textContent = `${c.satisfied ? "ok" : "failed"}: ${c.constraint}${c.detail ? ` (${c.detail})` : ""}`;
    ul.appendChild(li);
  }
}

$("run").onclick = async () => {
  const instruction = $("run-instruction").value.trim();
  if (!instruction) return say("type an instruction to run", "error");
  say(`following "${instruction}": reading, solving, building with physics …`);
  showChecks(null);
  try {
    const result = await api("POST", "/api/run", { instruction, seed: Number($("run-seed").value) || 0 });
    startReplay(result);
    showChecks(result);
    const n = result.placements.length;
    const ok = result.all_supported && !result.error;
    say(`${result.call}: ${n} block${n === 1 ? "" : "s"} placed, ${ok ? "all checks satisfied" : result.error || "some fell"}`, ok ? "ok" : "error");
  } catch (err) {
    say(err.message, "error");
  }
};

// ----- replay: blocks move from where they lay to where they came to rest, one by one -----
let steps = [];
let stepStart = 0;
const STEP_MS = 450;

function startReplay(result) {
  replay.clear();
  const meshes = {};
  for (const o of result.initial_scene) {
    const m = blockMesh(o.color, o.shape);
    m.position.set(...o.position);
    m.quaternion.set(...o.orientation);
    meshes[o.id] = m;
    replay.add(m);
  }
  const final = Object.fromEntries(result.final_scene.map((o) => [o.id, o]));
  steps = result.placements.map((p) => ({
    mesh: meshes[p.object_id],
    from: meshes[p.object_id].position.clone(),
    to: new THREE.Vector3(...final[p.object_id].position),
    q: new THREE.Quaternion(...final[p.object_id].orientation),
  }));
  const h = new THREE.Mesh(head.geometry, head.material);
  h.position.set(result.start_head[0], result.start_head[1], 0.001);
  replay.add(h);
  showBuilding(false);
  window.studio.replayDone = false;
  stepStart = performance.now();
}

function animateReplay(now) {
  if (!steps.length || !replay.visible || window.studio.replayDone) return;
  dirty = true;
  const t = (now - stepStart) / STEP_MS;
  steps.forEach((s, i) => {
    const f = Math.min(Math.max(t - i, 0), 1);
    if (f <= 0) return;
    const p = s.from.clone().lerp(s.to, f);
    p.z += Math.sin(Math.PI * f) * 0.12;
    s.mesh.position.copy(p);
    if (f >= 1) s.mesh.quaternion.copy(s.q);
  });
  if (t >= steps.length) window.studio.replayDone = true;
}

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== w || canvas.height !== h) {
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    dirty = true;
  }
}

renderer.setAnimationLoop((now) => {
  resize();
  animateReplay(now);
  if (!dirty) return;
  dirty = false;
  renderer.render(scene, camera);
});

// For scripts and the browser test: where a cell's click point is on the canvas (CSS pixels from
// its top-left corner): the table under a ground cell, the top face of the block under a higher one.
window.studio = {
  placements: () => placements.map(({ cell, color, shape }) => ({ cell, color, shape })),
  cellToCanvas(cell) {
    resize();
    camera.updateMatrixWorld();
    const p = new THREE.Vector3(cell[0] * E, cell[1] * E, cell[2] * E).project(camera);
    return { x: ((p.x + 1) / 2) * canvas.clientWidth, y: ((1 - p.y) / 2) * canvas.clientHeight };
  },
  replayDone: false,
  ready: true,
};
showDemos(await api("GET", "/api/demos"));
say("ready: pick a colour and a block, click cells to place blocks");
