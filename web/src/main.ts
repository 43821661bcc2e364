// The page: wiring of the team editor, the design, the animation and the downloads.
import * as api from "./api";
import type { S } from "./api";
import { drawEigenvalues, drawFormation, svgFigure, View, type Edge, type FormationPicture, type Point } from "./draw";
import { designJson, download, perRobotCsv, pythonSnippet } from "./exports";
import {
  CONVEX_ENDPOINT, PROBLEMS, decodeState, defaultState, designRequest, encodeState, fromExample,
  grid, line, regularPolygon, startsOf, type Request, type State,
} from "./model";
import { Player } from "./player";
import { editComplex, formatComplex, formatReal, parseComplex, parseReal } from "./numbers";
import { renderGain, renderVerification } from "./results";
import { entries, vector } from "./wire";

const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;

let st: State = defaultState();
/** the answer shown (a design or a repair) and the request that made the design */
let shown: { req: Request; answer: api.Design | S["RepairResponse"] } | null = null;
let examples: S["ExampleOut"][] = [];
let needsKey = false;
let topologies: Record<string, string[]> = {
  scalable: ["star", "cycle", "line", "tree", "custom"],
  hierarchical: ["star", "line", "tree", "cycle", "dense"],
  local: ["star", "line", "tree", "dense"],
};
let offered = PROBLEMS;
const view = new View();
let selected: number | null = null;
let drag: { kind: "targets" | "starts"; index: number } | null = null;
const player = new Player($("motion") as HTMLCanvasElement, $("scrub") as HTMLInputElement, $("time-out"), $("play"));

// -- messages -----------------------------------------------------------------------------

function say(text: string | null): void {
  const box = $("message");
  box.hidden = !text;
  box.textContent = text ?? "";
}

function mode(): string {
  return (document.querySelector('input[name="mode"]:checked') as HTMLInputElement).value;
}

// -- the formation picture ----------------------------------------------------------------

function picture(): FormationPicture {
  let edges: Edge[] = [];
  let roots: number[] = [];
  if (shown) {
    edges = shown.answer.graph.edges.map((e) => ({ source: e.source, target: e.target, re: e.weight.re, im: e.weight.im }));
    roots = shown.answer.graph.source_components.flat();
  }
  return {
    targets: st.agents.map((a) => ({ x: a.f.re, y: a.f.im })),
    starts: mode() === "starts" ? startsOf(st).map((c) => ({ x: c.re, y: c.im })) : null,
    edges, roots,
    allowed: st.radius > 0 ? radiusPairs() : st.allowed,
    forbidden: st.forbidden, selected,
  };
}

function radiusPairs(): [number, number][] {
  const out: [number, number][] = [];
  const n = st.agents.length;
  if (n > 400) return out;
  for (let i = 0; i < n; i++) {
    for (let j = i + 1; j < n; j++) {
      const d = Math.hypot(st.agents[i].f.re - st.agents[j].f.re, st.agents[i].f.im - st.agents[j].f.im);
      if (d <= st.radius) out.push([i, j]);
    }
  }
  return out;
}

function fitView(): void {
  const c = $("formation") as HTMLCanvasElement;
  const pts: Point[] = st.agents.map((a) => ({ x: a.f.re, y: a.f.im }));
  if (mode() === "starts") for (const s of startsOf(st)) pts.push({ x: s.re, y: s.im });
  if (pts.length < 2) pts.push({ x: -2, y: -1.5 }, { x: 2, y: 1.5 });
  view.fit(pts, Math.max(1, c.clientWidth), Math.max(1, c.clientHeight));
}

function redraw(): void {
  drawFormation($("formation") as HTMLCanvasElement, view, picture());
}

function hit(x: number, y: number, kind: "targets" | "starts"): number | null {
  const pts = kind === "starts" ? startsOf(st) : st.agents.map((a) => a.f);
  let best: number | null = null, bd = 14;
  pts.forEach((p, i) => {
    const q = view.px({ x: p.re, y: p.im });
    const d = Math.hypot(q.x - x, q.y - y);
    if (d < bd) { bd = d; best = i; }
  });
  return best;
}

function changed(keepDesign = false): void {
  if (!keepDesign) {
    shown = null;
    renderResults();
  }
  saveUrl();
  redraw();
  renderAgents();
  renderLinkCount();
}

function installCanvas(): void {
  const c = $("formation") as HTMLCanvasElement;
  const at = (ev: PointerEvent) => {
    const r = c.getBoundingClientRect();
    return { x: ev.clientX - r.left, y: ev.clientY - r.top };
  };
  c.addEventListener("pointerdown", (ev) => {
    const p = at(ev);
    const m = mode();
    if (m === "targets" || m === "starts") {
      const i = hit(p.x, p.y, m);
      if (i !== null) {
        drag = { kind: m, index: i };
        if (m === "starts" && !st.starts) st.starts = startsOf(st).map((s) => ({ ...s }));
        c.setPointerCapture(ev.pointerId);
      } else if (m === "targets") {
        const w = view.world(p.x, p.y);
        const a = parseReal(($("default-a") as HTMLInputElement).value, "default a");
        const b = parseReal(($("default-b") as HTMLInputElement).value, "default b");
        st.agents.push({ f: { re: round4(w.x), im: round4(w.y) }, a, b });
        if (st.starts) st.starts.push({ re: round4(w.x), im: round4(w.y) });
        changed();
      }
      return;
    }
    const i = hit(p.x, p.y, "targets");
    if (i === null) { selected = null; redraw(); return; }
    if (selected === null || selected === i) { selected = selected === i ? null : i; redraw(); return; }
    const s = selected;
    selected = null;
    if (m === "allowed") {
      const [u, v] = s < i ? [s, i] : [i, s];
      const k = st.allowed.findIndex(([x, y]) => x === u && y === v);
      if (k >= 0) st.allowed.splice(k, 1); else st.allowed.push([u, v]);
      st.radius = 0;
      ($("radius") as HTMLInputElement).value = "0";
    } else {
      const k = st.forbidden.findIndex(([x, y]) => x === s && y === i);
      if (k >= 0) st.forbidden.splice(k, 1); else st.forbidden.push([s, i]);
    }
    changed(true);
  });
  c.addEventListener("pointermove", (ev) => {
    if (!drag) return;
    const p = at(ev);
    const w = view.world(p.x, p.y);
    const value = { re: round4(w.x), im: round4(w.y) };
    if (drag.kind === "targets") st.agents[drag.index].f = value;
    else if (st.starts) st.starts[drag.index] = value;
    redraw();
  });
  const end = () => {
    if (!drag) return;
    const kind = drag.kind;
    drag = null;
    fitView();
    changed(kind === "starts");
  };
  c.addEventListener("pointerup", end);
  c.addEventListener("pointercancel", end);
}

function round4(x: number): number {
  return Number(x.toFixed(4));
}

// -- the agents table (exact values) ------------------------------------------------------

const TABLE_LIMIT = 100;

function renderAgents(): void {
  $("agent-count").textContent = String(st.agents.length);
  const box = $("agents-table");
  const n = st.agents.length;
  if (n > TABLE_LIMIT) {
    box.innerHTML = `<p class="notes">${n} agents: exact values are edited here for up to ${TABLE_LIMIT}; pick a preset with fewer agents to type them.</p>`;
    return;
  }
  const starts = st.starts;
  const rows = st.agents.map((a, i) => `<tr><th scope="row">${i}</th>
    <td><input aria-label="target of agent ${i}" data-i="${i}" data-k="f" value="${editComplex(a.f.re, a.f.im)}"></td>
    <td><input class="short" aria-label="a of agent ${i}" data-i="${i}" data-k="a" value="${a.a}"></td>
    <td><input class="short" aria-label="b of agent ${i}" data-i="${i}" data-k="b" value="${a.b}"></td>
    <td>${starts ? `<input aria-label="start of agent ${i}" data-i="${i}" data-k="x0" value="${editComplex(starts[i].re, starts[i].im)}">` : "random"}</td>
    <td><button type="button" data-remove="${i}" aria-label="remove agent ${i}">×</button></td></tr>`);
  box.innerHTML = `<table><caption class="notes">Targets f as complex numbers (x + y j); the agent model ẋ = a x + b u.</caption>
    <thead><tr><th scope="col">agent</th><th scope="col">target f</th><th scope="col">a</th><th scope="col">b</th><th scope="col">start</th><th scope="col"><span class="notes">remove</span></th></tr></thead>
    <tbody>${rows.join("")}</tbody></table>`;
}

function installAgentsTable(): void {
  const box = $("agents-table");
  box.addEventListener("change", (ev) => {
    const input = ev.target as HTMLInputElement;
    const i = Number(input.dataset.i);
    const k = input.dataset.k;
    if (!k) return;
    try {
      if (k === "f") st.agents[i].f = parseComplex(input.value);
      else if (k === "x0" && st.starts) st.starts[i] = parseComplex(input.value);
      else if (k === "a") st.agents[i].a = parseReal(input.value, `a of agent ${i}`);
      else if (k === "b") st.agents[i].b = parseReal(input.value, `b of agent ${i}`);
      input.removeAttribute("aria-invalid");
      say(null);
      fitView();
      changed(k === "x0");
    } catch (e) {
      input.setAttribute("aria-invalid", "true");
      say(`Agent ${i}, ${k === "f" ? "target" : k === "x0" ? "start" : k}: ${(e as Error).message}`);
    }
  });
  box.addEventListener("click", (ev) => {
    const b = (ev.target as HTMLElement).closest("button[data-remove]") as HTMLButtonElement | null;
    if (!b) return;
    const i = Number(b.dataset.remove);
    st.agents.splice(i, 1);
    if (st.starts) st.starts.splice(i, 1);
    const keep = (p: [number, number]) => p[0] !== i && p[1] !== i;
    const shift = (p: [number, number]): [number, number] => [p[0] > i ? p[0] - 1 : p[0], p[1] > i ? p[1] - 1 : p[1]];
    st.allowed = st.allowed.filter(keep).map(shift);
    st.forbidden = st.forbidden.filter(keep).map(shift);
    fitView();
    changed();
  });
}

// -- the problem and its options ----------------------------------------------------------

function options(list: string[], value: string): string {
  return list.map((t) => `<option value="${t}"${t === value ? " selected" : ""}>${t === "custom" ? "custom: convex design over the allowed links" : t}</option>`).join("");
}

function field(id: string, label: string, value: number | string): string {
  return `<label for="${id}">${label}</label><input id="${id}" value="${value}" size="6">`;
}

function renderProblem(): void {
  ($("problem") as HTMLSelectElement).innerHTML = offered
    .map((p) => `<option value="${p.id}"${p.id === st.problem ? " selected" : ""}>${p.label}</option>`).join("");
  const topo = $("topology") as HTMLSelectElement;
  const box = $("topology-box");
  const params = $("params");
  box.hidden = st.problem === "rigid" || st.problem === "circular";
  if (st.problem === "scalable") {
    if (!topologies.scalable.includes(st.topology)) st.topology = "star";
    topo.innerHTML = options(topologies.scalable, st.topology);
    params.innerHTML = st.topology === "custom"
      ? field("p-alpha", "decay rate α", st.alpha)
      : field("p-margin", "margin", st.margin);
  } else if (st.problem === "hierarchical") {
    if (!topologies.hierarchical.includes(st.topology)) st.topology = "star";
    topo.innerHTML = options(topologies.hierarchical, st.topology);
    params.innerHTML = `<label for="p-local">groups' topology</label><select id="p-local">${options(topologies.local, st.local)}</select>`
      + field("p-margin", "margin", st.margin) + field("p-group", "group size (0: about √n)", st.groupSize);
  } else if (st.problem === "rigid") {
    params.innerHTML = field("p-size", "size d", st.size) + '<span class="notes">leaders: agents 0 and 1</span>';
  } else {
    params.innerHTML = field("p-rate", "angular rate", st.rate)
      + `<label><input type="checkbox" id="p-target"${st.target ? " checked" : ""}> encircle a target at 0</label>`;
  }
  params.innerHTML += `<label for="p-repair">repair method</label><select id="p-repair">
    <option value="pseudoinverse"${st.repairMethod === "pseudoinverse" ? " selected" : ""}>pseudoinverse (the paper's)</option>
    <option value="convex"${st.repairMethod === "convex" ? " selected" : ""}>convex (certified)</option></select>`;
}

function readParams(): void {
  const num = (id: string, name: string) => {
    const el = document.getElementById(id) as HTMLInputElement | null;
    return el ? parseReal(el.value, name) : null;
  };
  const m = num("p-margin", "margin"); if (m !== null) st.margin = m;
  const a = num("p-alpha", "decay rate α"); if (a !== null) st.alpha = a;
  const s = num("p-size", "size d"); if (s !== null) st.size = s;
  const r = num("p-rate", "angular rate"); if (r !== null) st.rate = r;
  const g = num("p-group", "group size"); if (g !== null) st.groupSize = Math.max(0, Math.round(g));
  const t = document.getElementById("p-target") as HTMLInputElement | null; if (t) st.target = t.checked;
  const l = document.getElementById("p-local") as HTMLSelectElement | null; if (l) st.local = l.value;
  const rm = document.getElementById("p-repair") as HTMLSelectElement | null;
  if (rm) st.repairMethod = rm.value === "convex" ? "convex" : "pseudoinverse";
  st.radius = parseReal(($("radius") as HTMLInputElement).value, "communication radius");
}

function renderLinkCount(): void {
  const parts = [];
  if (st.radius > 0) parts.push(`links within ${formatReal(st.radius)}`);
  else if (st.allowed.length) parts.push(`${st.allowed.length} allowed link${st.allowed.length > 1 ? "s" : ""}`);
  if (st.forbidden.length) parts.push(`${st.forbidden.length} forbidden`);
  $("link-count").textContent = parts.join(", ");
}

// -- design, repair -----------------------------------------------------------------------

function renderResults(): void {
  renderVerification($("verification"), shown, st);
  renderGain($("gain"), $("robots"), shown, st);
  const eig = shown ? vector(shown.answer.eigenvalues) : { re: new Float64Array(0), im: new Float64Array(0) };
  drawEigenvalues($("eigen") as HTMLCanvasElement, eig.re, eig.im, shown?.answer.verification.margin ?? null);
  const snippet = $("snippet") as HTMLTextAreaElement;
  try {
    snippet.value = pythonSnippet(shown?.req ?? designRequest(st), window.location.origin, needsKey);
  } catch {
    snippet.value = "";
  }
}

async function runDesign(): Promise<void> {
  say(null);
  try {
    readParams();
    const req = designRequest(st);
    saveUrl();
    const answer = await api.design(req.endpoint, req.body);
    shown = { req, answer };
    player.clear();
    renderResults();
    redraw();
    if (answer.verification.converges === false) say(notConverging(answer.verification));
  } catch (e) {
    shown = null;
    renderResults();
    redraw();
    say(failure(e));
  }
}

function notConverging(v: S["DesignVerificationOut"]): string {
  const hints = st.topology === "custom" && st.problem === "scalable"
    ? "allow more links (or a larger communication radius), or ask for a smaller decay rate α"
    : "forbid fewer links, use the convex repair, or pick another topology";
  return `This design does not converge (margin ${v.margin === null || v.margin === undefined ? "n/a" : formatReal(v.margin)}).`
    + ((v.notes ?? []).length ? ` ${(v.notes ?? []).join(" ")}` : "") + ` What to change: ${hints}.`;
}

function failure(e: unknown): string {
  if (e instanceof api.ApiError && e.status === 401) showKeyBox(true);
  return e instanceof Error ? e.message : String(e);
}

async function runRepair(): Promise<void> {
  say(null);
  try {
    readParams();
    if (!st.forbidden.length) throw new Error("Draw the forbidden links first: choose “draw forbidden links”, then click the agent that must not be heard and the agent that must not listen.");
    if (!shown || !("problem" in shown.answer)) throw new Error("Design first: the repair changes the gain of the design shown.");
    const d = shown.answer;
    if (!d.eigenvectors) {
      throw new Error("This design has no eigenvector matrix to keep (the star, cycle, line, tree and hierarchical closed forms have none): pick topology “custom” and run the convex design with the forbidden links instead.");
    }
    const body: S["RepairRequest"] = {
      agents: { kind: "diagonal", a: st.agents.map((x) => x.a), b: st.agents.map((x) => x.b) },
      gain: d.gain, eigenvalues: d.eigenvalues, eigenvectors: d.eigenvectors,
      block_sizes: d.block_sizes, formation: d.formation,
      forbidden: st.forbidden.map(([source, target]) => ({ source, target })),
      method: st.repairMethod,
    };
    const answer = await api.repair(body);
    shown = { req: shown.req, answer };
    renderResults();
    redraw();
    if (answer.verification.converges === false) say(notConverging(answer.verification));
  } catch (e) {
    say(failure(e));
  }
}

// -- simulation ---------------------------------------------------------------------------

function tFinal(): number {
  const text = ($("t-final") as HTMLInputElement).value.trim();
  if (text && text !== "auto") return parseReal(text, "final time");
  const margin = shown?.answer.verification.margin ?? st.margin;
  const settle = Math.min(60, Math.max(3, 6 / Math.max(Math.abs(margin ?? 1), 0.1)));
  if (st.problem === "circular") return Math.max(settle, (4 * Math.PI) / Math.max(Math.abs(st.rate), 1e-3));
  return settle;
}

async function runSimulation(): Promise<void> {
  say(null);
  try {
    readParams();
    const req = shown?.req ?? designRequest(st);
    const starts = startsOf(st);
    const x0 = { re: starts.map((c) => c.re), im: starts.map((c) => c.im) };
    if (req.endpoint === "/v1/formations/circular" && st.target) { x0.re.push(0); x0.im.push(0); }
    const n = x0.re.length;
    const samples = Math.max(2, Math.min(301, Math.floor(2_000_000 / n)));
    const T = tFinal();
    const design = { endpoint: req.endpoint, body: req.body } as S["SimulateRequest"]["design"];
    const body: S["SimulateRequest"] = { design, x0, t_final: T, samples, encoding: "base64" };
    const answer = await api.simulate(body);
    const targets = st.agents.map((a) => ({ x: a.f.re, y: a.f.im }));
    player.load(answer.trajectory, targets);
    const tr = answer.trajectory;
    $("sim-notes").textContent = [
      `${tr.method}: ${tr.target}.`,
      tr.limit_distance !== null && tr.limit_distance !== undefined ? `Distance to the predicted limit at t = ${formatReal(T)}: ${formatReal(tr.limit_distance)} (relative).` : "",
      ...tr.notes,
    ].filter(Boolean).join(" ");
    saveUrl();
  } catch (e) {
    say(failure(e));
  }
}

// -- URL, key, presets --------------------------------------------------------------------

function saveUrl(): void {
  history.replaceState(null, "", `#s=${encodeState(st)}`);
}

function showKeyBox(show: boolean): void {
  $("key-box").hidden = !show;
  needsKey = needsKey || show;
}

function place(kind: string, n: number): void {
  if (kind.startsWith("example:")) {
    const ex = examples.find((e) => e.name === kind.slice(8));
    const next = ex ? fromExample(ex, st) : null;
    if (next) st = next;
  } else {
    const f = kind === "line" ? line(n) : kind === "grid" ? grid(n) : regularPolygon(n);
    const a = parseReal(($("default-a") as HTMLInputElement).value, "default a");
    const b = parseReal(($("default-b") as HTMLInputElement).value, "default b");
    st.agents = f.map((p) => ({ f: p, a, b }));
    st.starts = null; st.allowed = []; st.forbidden = [];
  }
  selected = null;
  renderProblem();
  fitView();
  changed();
}

function renderPresets(): void {
  const list = [
    ["ngon", "regular n-gon"], ["line", "line"], ["grid", "grid"],
    ...examples.filter((e) => fromExample(e, st)).map((e) => [`example:${e.name}`, `paper: ${e.name}`]),
  ];
  ($("preset") as HTMLSelectElement).innerHTML = list.map(([v, t]) => `<option value="${v}">${t}</option>`).join("");
}

/** Which problems and topologies this server offers, read from its OpenAPI document. */
async function readDocument(): Promise<void> {
  const doc = await api.openapiDocument();
  const paths = Object.keys((doc.paths ?? {}) as object);
  offered = PROBLEMS.filter((p) => paths.includes(p.endpoint));
  const schemas = ((doc.components as Record<string, unknown> | undefined)?.schemas ?? {}) as Record<string, { properties?: Record<string, { enum?: string[] }> }>;
  const en = (schema: string, prop: string) => schemas[schema]?.properties?.[prop]?.enum;
  const scalable = en("FormationRequest", "topology");
  if (scalable) {
    topologies.scalable = scalable.filter((t) => t !== "custom");
    if (paths.includes(CONVEX_ENDPOINT)) topologies.scalable.push("custom");
  }
  topologies.hierarchical = en("HierarchicalRequest", "leaders") ?? topologies.hierarchical;
  topologies.local = en("HierarchicalRequest", "local") ?? topologies.local;
  // a key is required when an operation's security lists no empty requirement ({} means optional)
  const ops = (doc.paths ?? {}) as Record<string, Record<string, { security?: object[] }>>;
  const security = ops["/v1/examples"]?.get?.security;
  showKeyBox(Array.isArray(security) && security.length > 0 && security.every((r) => Object.keys(r).length > 0));
}

// -- start --------------------------------------------------------------------------------

function install(): void {
  api.setBusyListener((busy, what) => {
    $("busy").hidden = !busy;
    $("busy-text").textContent = `${what}…`;
    for (const id of ["design", "repair", "simulate"]) ($(id) as HTMLButtonElement).disabled = busy;
  });
  $("cancel").addEventListener("click", () => api.cancel());
  const key = $("api-key") as HTMLInputElement;
  key.value = api.getApiKey();
  key.addEventListener("change", () => api.setApiKey(key.value));
  $("key-form").addEventListener("submit", (ev) => { ev.preventDefault(); api.setApiKey(key.value); });
  $("apply-preset").addEventListener("click", () => {
    try {
      const n = Math.round(parseReal(($("preset-n") as HTMLInputElement).value, "number of agents"));
      if (n < 2 || n > 5000) throw new Error("number of agents: between 2 and 5000");
      place(($("preset") as HTMLSelectElement).value, n);
    } catch (e) { say(failure(e)); }
  });
  $("clear").addEventListener("click", () => { st.agents = []; st.starts = null; st.allowed = []; st.forbidden = []; fitView(); changed(); });
  $("apply-ab").addEventListener("click", () => {
    try {
      const a = parseReal(($("default-a") as HTMLInputElement).value, "default a");
      const b = parseReal(($("default-b") as HTMLInputElement).value, "default b");
      for (const x of st.agents) { x.a = a; x.b = b; }
      say(null);
      changed();
    } catch (e) { say(failure(e)); }
  });
  for (const r of document.querySelectorAll('input[name="mode"]')) {
    r.addEventListener("change", () => {
      selected = null;
      const m = mode();
      $("hint").textContent = {
        targets: "Click to place a target point; drag a point to move it.",
        starts: "Drag a starting point (squares) to move it; “Random starts” draws new ones.",
        allowed: "Click two agents to allow (or remove) a link between them; the convex design may use only these.",
        forbidden: "Click the agent that must not be heard, then the agent that must not listen to it.",
      }[m] ?? "";
      fitView();
      redraw();
    });
  }
  $("problem").addEventListener("change", () => {
    st.problem = ($("problem") as HTMLSelectElement).value as State["problem"];
    renderProblem();
    changed();
  });
  $("topology").addEventListener("change", () => {
    st.topology = ($("topology") as HTMLSelectElement).value;
    renderProblem();
    changed();
  });
  $("params").addEventListener("change", (ev) => {
    // the repair method changes no design; every other option does
    const keep = (ev.target as HTMLElement).id === "p-repair";
    try { readParams(); say(null); changed(keep); } catch (e) { say(failure(e)); }
  });
  $("radius").addEventListener("change", () => { try { readParams(); say(null); changed(true); } catch (e) { say(failure(e)); } });
  $("clear-links").addEventListener("click", () => { st.allowed = []; st.forbidden = []; st.radius = 0; ($("radius") as HTMLInputElement).value = "0"; changed(true); });
  $("design").addEventListener("click", () => void runDesign());
  $("repair").addEventListener("click", () => void runRepair());
  $("simulate").addEventListener("click", () => void runSimulation());
  $("random-starts").addEventListener("click", () => { st.starts = null; st.seed = (st.seed % 100000) + 1; fitView(); changed(true); });
  $("dl-json").addEventListener("click", () => {
    if (!shown) { say("Design first: there is no design to download yet."); return; }
    download("design.json", designJson(shown.req, shown.answer), "application/json");
  });
  $("dl-csv").addEventListener("click", () => {
    if (!shown) { say("Design first: there is no gain to download yet."); return; }
    download("gains.csv", perRobotCsv(shown.answer.gain, st), "text/csv");
  });
  $("dl-svg").addEventListener("click", () => download("formation.svg", svgFigure(picture(), figureTitle()), "image/svg+xml"));
  $("dl-png").addEventListener("click", () => {
    ($("formation") as HTMLCanvasElement).toBlob((b) => { if (b) download("formation.png", b); }, "image/png");
  });
  $("dl-py").addEventListener("click", () => {
    try {
      download("design.py", pythonSnippet(shown?.req ?? designRequest(st), window.location.origin, needsKey), "text/x-python");
    } catch (e) { say(failure(e)); }
  });
  $("copy-link").addEventListener("click", () => {
    saveUrl();
    void navigator.clipboard?.writeText(window.location.href).catch(() => undefined);
  });
  ($("speed") as HTMLSelectElement).addEventListener("change", () => player.setSpeed(Number(($("speed") as HTMLSelectElement).value)));
  window.addEventListener("resize", () => { fitView(); redraw(); renderResults(); player.draw(); });
  installCanvas();
  installAgentsTable();
  player.clear();
}

function figureTitle(): string {
  const p = offered.find((x) => x.id === st.problem)?.label ?? st.problem;
  const v = shown?.answer.verification;
  return `${p}, ${st.agents.length} agents${v ? `: converges ${v.converges}, margin ${formatReal(v.margin ?? NaN)}` : ""}`;
}

async function start(): Promise<void> {
  install();
  const hash = window.location.hash.match(/^#s=(.+)$/);
  let fromUrl = false;
  if (hash) {
    try { st = decodeState(hash[1]); fromUrl = true; } catch { say("The link's design could not be read; starting from the default."); }
  }
  ($("radius") as HTMLInputElement).value = String(st.radius);
  if (st.tFinal !== null) ($("t-final") as HTMLInputElement).value = String(st.tFinal);
  try {
    await readDocument();
  } catch (e) {
    say(failure(e));
  }
  renderProblem();
  fitView();
  changed();
  try {
    examples = (await api.examples()).examples;
    renderPresets();
    $("server").textContent = `${examples.length} paper examples`;
  } catch (e) {
    renderPresets();
    say(failure(e));
  }
  if (fromUrl && st.agents.length >= 2) await runDesign();
  document.body.dataset.ready = "true";
}

// a handle for the browser tests and for the curious: the state and the picture's coordinates
Object.assign(window, {
  formationDesigner: {
    state: () => st,
    pixelOf: (i: number, kind: "targets" | "starts" = "targets") => {
      const p = kind === "starts" ? startsOf(st)[i] : st.agents[i].f;
      return view.px({ x: p.re, y: p.im });
    },
    player,
    formatComplex,
    entries,
  },
});

void start();
