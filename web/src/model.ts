// The page's state: the team, the problem and its options; presets, the URL form, request bodies.
import type { DesignEndpoint, S } from "./api";
import type { C } from "./numbers";
import { vector } from "./wire";

export interface Agent {
  f: C;
  a: number;
  b: number;
}

export type ProblemId = "scalable" | "rigid" | "circular" | "hierarchical";

export interface Problem {
  id: ProblemId;
  label: string;
  endpoint: DesignEndpoint;
}

/** The problems the page knows; only those whose endpoint the server's OpenAPI document lists are offered. */
export const PROBLEMS: Problem[] = [
  { id: "scalable", label: "Scalable formation (Problem 1)", endpoint: "/v1/formations" },
  { id: "rigid", label: "Rigid formation: two leaders fix size and rotation (Problem 2)", endpoint: "/v1/formations/rigid" },
  { id: "circular", label: "Circular motion / encircling a target (Problem 3)", endpoint: "/v1/formations/circular" },
  { id: "hierarchical", label: "Hierarchical: groups with leaders (Section V)", endpoint: "/v1/hierarchical" },
];

/** Topology `custom` of the scalable problem: the convex design over the allowed links. */
export const CONVEX_ENDPOINT: DesignEndpoint = "/v1/topology/design";

export interface State {
  agents: Agent[];
  /** starting points of the simulation; null: drawn from `seed` */
  starts: C[] | null;
  seed: number;
  problem: ProblemId;
  topology: string;
  margin: number;
  size: number;
  rate: number;
  target: boolean;
  local: string;
  groupSize: number;
  alpha: number;
  radius: number;
  /** allowed links, undirected pairs i < j */
  allowed: [number, number][];
  /** forbidden links source → target */
  forbidden: [number, number][];
  repairMethod: "pseudoinverse" | "convex";
  tFinal: number | null;
}

export function defaultState(): State {
  return {
    agents: regularPolygon(5).map((f) => ({ f, a: 0, b: 1 })),
    starts: null, seed: 1, problem: "scalable", topology: "star", margin: 1, size: 1, rate: 1,
    target: false, local: "star", groupSize: 0, alpha: 0.5, radius: 0, allowed: [], forbidden: [],
    repairMethod: "pseudoinverse", tFinal: null,
  };
}

// -- presets ------------------------------------------------------------------------------

export function regularPolygon(n: number): C[] {
  return Array.from({ length: n }, (_, k) => {
    const t = (2 * Math.PI * k) / n;
    // rounded to 12 digits so that the URL and the snippet stay readable
    return { re: round(Math.cos(t)), im: round(Math.sin(t)) };
  });
}

export function line(n: number): C[] {
  return Array.from({ length: n }, (_, k) => ({ re: n === 1 ? 0 : round(-1 + (2 * k) / (n - 1)), im: 0 }));
}

export function grid(n: number): C[] {
  const cols = Math.ceil(Math.sqrt(n));
  const rows = Math.ceil(n / cols);
  const step = 2 / Math.max(cols - 1, rows - 1, 1);
  return Array.from({ length: n }, (_, k) => ({
    re: round(-1 + (k % cols) * step),
    im: round(1 - Math.floor(k / cols) * step),
  }));
}

function round(x: number): number {
  const r = Number(x.toPrecision(12));
  return Object.is(r, -0) || Math.abs(r) < 1e-12 ? 0 : r;
}

/** A reproducible random number generator (mulberry32). */
export function rng(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** The simulation's starting points: the dragged ones, or random around the formation. */
export function startsOf(st: State): C[] {
  const n = st.agents.length;
  if (st.starts && st.starts.length === n) return st.starts;
  const r = rng(st.seed);
  let span = 1;
  for (const a of st.agents) span = Math.max(span, Math.hypot(a.f.re, a.f.im));
  return Array.from({ length: n }, () => ({ re: round((2 * r() - 1) * 2 * span), im: round((2 * r() - 1) * 2 * span) }));
}

/** An example of the paper (from /v1/examples) as a state, when it is a design the page can show. */
export function fromExample(ex: S["ExampleOut"], base: State): State | null {
  const body = ex.body as Record<string, unknown>;
  const agents = body.agents as { a?: S["VectorInput"]; b?: S["VectorInput"] } | undefined;
  if (!agents || agents.a === undefined || agents.b === undefined || body.formation === undefined) return null;
  const f = vector(body.formation as S["VectorInput"]);
  const a = vector(agents.a), b = vector(agents.b);
  if (a.im.some((x) => x !== 0) || b.im.some((x) => x !== 0)) return null;
  const st: State = { ...base, starts: null, allowed: [], forbidden: [] };
  st.agents = Array.from(f.re, (re, i) => ({ f: { re: round(re), im: round(f.im[i]) }, a: a.re[i], b: b.re[i] }));
  switch (ex.endpoint) {
    case "/v1/formations":
      st.problem = "scalable";
      st.topology = String(body.topology ?? "star");
      if (typeof body.margin === "number") st.margin = body.margin;
      break;
    case "/v1/formations/rigid":
      st.problem = "rigid";
      if (typeof body.size === "number") st.size = body.size;
      break;
    case "/v1/formations/circular":
      st.problem = "circular";
      if (typeof body.rate === "number") st.rate = body.rate;
      st.target = body.target === true;
      break;
    case "/v1/hierarchical":
      st.problem = "hierarchical";
      st.topology = String(body.leaders ?? "star");
      st.local = String(body.local ?? "star");
      break;
    case "/v1/topology/design":
      st.problem = "scalable";
      st.topology = "custom";
      if (typeof body.alpha === "number") st.alpha = body.alpha;
      for (const e of (body.forbidden_edges as S["EdgeRef"][] | undefined) ?? []) st.forbidden.push([e.source, e.target]);
      break;
    default:
      return null;
  }
  return st;
}

// -- the request bodies -------------------------------------------------------------------

export interface Request {
  endpoint: DesignEndpoint;
  body: Record<string, unknown>;
}

function agentsBody(st: State): S["DiagonalAgents"] {
  return { kind: "diagonal", a: st.agents.map((x) => x.a), b: st.agents.map((x) => x.b) };
}

function formationBody(st: State): S["ComplexVector"] {
  return { re: st.agents.map((x) => x.f.re), im: st.agents.map((x) => x.f.im) };
}

/** Allowed links as directed edges (both ways of each drawn link), or within the radius. */
export function allowedEdges(st: State): S["EdgeRef"][] {
  const out: S["EdgeRef"][] = [];
  const n = st.agents.length;
  if (st.radius > 0) {
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        const d = Math.hypot(st.agents[i].f.re - st.agents[j].f.re, st.agents[i].f.im - st.agents[j].f.im);
        if (i !== j && d <= st.radius) out.push({ source: i, target: j });
      }
    }
    return out;
  }
  for (const [i, j] of st.allowed) {
    out.push({ source: i, target: j }, { source: j, target: i });
  }
  return out;
}

/** Tree topology: each agent listens to the nearest agent placed before it (agent 0 the root). */
export function nearestParents(st: State): number[] {
  return st.agents.map((x, i) => {
    let best = -1, bd = Infinity;
    for (let j = 0; j < i; j++) {
      const d = Math.hypot(x.f.re - st.agents[j].f.re, x.f.im - st.agents[j].f.im);
      if (d < bd) { bd = d; best = j; }
    }
    return best;
  });
}

export function designRequest(st: State): Request {
  const n = st.agents.length;
  if (n < 2) throw new Error("Place at least two agents (click on the picture, or pick a preset).");
  const agents = agentsBody(st);
  const formation = formationBody(st);
  switch (st.problem) {
    case "scalable": {
      if (st.topology === "custom") {
        const allowed = allowedEdges(st);
        const body: S["TopologyDesignRequest"] = { agents, formation, alpha: st.alpha };
        if (allowed.length) body.allowed_edges = allowed;
        if (st.forbidden.length) body.forbidden_edges = st.forbidden.map(([source, target]) => ({ source, target }));
        return { endpoint: CONVEX_ENDPOINT, body: body as unknown as Record<string, unknown> };
      }
      const body: S["FormationRequest"] = {
        agents, formation, topology: st.topology as S["FormationRequest"]["topology"], margin: st.margin,
      };
      if (st.topology === "tree") body.parent = nearestParents(st);
      return { endpoint: "/v1/formations", body: body as unknown as Record<string, unknown> };
    }
    case "rigid": {
      const body: S["RigidRequest"] = { agents, formation, size: st.size };
      return { endpoint: "/v1/formations/rigid", body: body as unknown as Record<string, unknown> };
    }
    case "circular": {
      const body: S["CircularRequest"] = { agents, formation, rate: st.rate, target: st.target };
      return { endpoint: "/v1/formations/circular", body: body as unknown as Record<string, unknown> };
    }
    case "hierarchical": {
      const body: S["HierarchicalRequest"] = {
        agents, formation, margin: st.margin,
        leaders: st.topology as S["HierarchicalRequest"]["leaders"],
        local: st.local as S["HierarchicalRequest"]["local"],
      };
      if (st.groupSize > 0) body.group_size = st.groupSize;
      return { endpoint: "/v1/hierarchical", body: body as unknown as Record<string, unknown> };
    }
  }
}

// -- the URL ------------------------------------------------------------------------------

/** The state as a compact URL fragment (base64url of JSON). */
export function encodeState(st: State): string {
  const preset = presetOf(st);
  const compact = {
    v: 1,
    f: preset ? undefined : st.agents.map((x) => [x.f.re, x.f.im]),
    pre: preset ?? undefined,
    ab: st.agents.every((x) => x.a === 0 && x.b === 1) ? undefined : st.agents.map((x) => [x.a, x.b]),
    x0: st.starts ? st.starts.map((c) => [c.re, c.im]) : undefined,
    seed: st.seed, p: st.problem, t: st.topology, m: st.margin, s: st.size, r: st.rate, tg: st.target,
    l: st.local, g: st.groupSize, al: st.alpha, rad: st.radius, ok: st.allowed, no: st.forbidden,
    rm: st.repairMethod, T: st.tFinal,
  };
  const bytes = new TextEncoder().encode(JSON.stringify(compact));
  let bin = "";
  for (let k = 0; k < bytes.length; k++) bin += String.fromCharCode(bytes[k]);
  return btoa(bin).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

const PRESETS: Record<string, (n: number) => C[]> = { ngon: regularPolygon, line, grid };

/** The preset [kind, n] whose points the team's targets are exactly, if any (a short URL). */
function presetOf(st: State): [string, number] | null {
  const n = st.agents.length;
  if (n < 2) return null;
  for (const [kind, make] of Object.entries(PRESETS)) {
    const f = make(n);
    if (f.every((p, i) => p.re === st.agents[i].f.re && p.im === st.agents[i].f.im)) return [kind, n];
  }
  return null;
}

export function decodeState(text: string): State {
  const bin = atob(text.replace(/-/g, "+").replace(/_/g, "/"));
  const bytes = Uint8Array.from(bin, (ch) => ch.charCodeAt(0));
  const c = JSON.parse(new TextDecoder().decode(bytes));
  const d = defaultState();
  const pairs = (x: unknown): [number, number][] =>
    Array.isArray(x) ? x.filter((p) => Array.isArray(p) && p.length === 2).map((p) => [Number(p[0]), Number(p[1])]) : [];
  const make = Array.isArray(c.pre) ? PRESETS[String(c.pre[0])] : undefined;
  const count = Array.isArray(c.pre) ? Math.round(Number(c.pre[1])) : 0;
  const f: [number, number][] = make && count >= 2 && count <= 5000
    ? make(count).map((p) => [p.re, p.im])
    : pairs(c.f);
  const ab = pairs(c.ab);
  const x0 = pairs(c.x0);
  return {
    agents: f.map(([re, im], i) => ({ f: { re, im }, a: ab[i]?.[0] ?? 0, b: ab[i]?.[1] ?? 1 })),
    starts: x0.length === f.length && x0.length > 0 ? x0.map(([re, im]) => ({ re, im })) : null,
    seed: Number(c.seed ?? d.seed), problem: (c.p ?? d.problem) as ProblemId, topology: String(c.t ?? d.topology),
    margin: Number(c.m ?? d.margin), size: Number(c.s ?? d.size), rate: Number(c.r ?? d.rate), target: c.tg === true,
    local: String(c.l ?? d.local), groupSize: Number(c.g ?? 0), alpha: Number(c.al ?? d.alpha),
    radius: Number(c.rad ?? 0), allowed: pairs(c.ok), forbidden: pairs(c.no),
    repairMethod: c.rm === "convex" ? "convex" : "pseudoinverse",
    tFinal: typeof c.T === "number" ? c.T : null,
  };
}
