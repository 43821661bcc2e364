// Canvas pictures: the formation with its graph, the eigenvalues, the motion; and the SVG figure.
import { formatComplex, formatReal } from "./numbers";

export interface Point { x: number; y: number }
export interface Edge { source: number; target: number; re: number; im: number }

/** World (the complex plane, Im up) to canvas pixels. */
export class View {
  cx = 0; cy = 0; scale = 1; width = 1; height = 1;

  fit(points: Point[], width: number, height: number, pad = 36): void {
    this.width = width;
    this.height = height;
    if (points.length === 0) {
      this.cx = 0; this.cy = 0; this.scale = Math.min(width, height) / 4;
      return;
    }
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const p of points) {
      x0 = Math.min(x0, p.x); x1 = Math.max(x1, p.x); y0 = Math.min(y0, p.y); y1 = Math.max(y1, p.y);
    }
    const span = Math.max(x1 - x0, y1 - y0, 1e-9);
    this.cx = (x0 + x1) / 2; this.cy = (y0 + y1) / 2;
    this.scale = Math.min((width - 2 * pad) / Math.max(x1 - x0, span * 0.05),
                          (height - 2 * pad) / Math.max(y1 - y0, span * 0.05));
    if (!Number.isFinite(this.scale) || this.scale <= 0) this.scale = 1;
  }

  px(p: Point): Point {
    return { x: this.width / 2 + (p.x - this.cx) * this.scale, y: this.height / 2 - (p.y - this.cy) * this.scale };
  }

  world(x: number, y: number): Point {
    return { x: this.cx + (x - this.width / 2) / this.scale, y: this.cy - (y - this.height / 2) / this.scale };
  }
}

/** Sizes the canvas's backing store to its CSS box (device pixels); returns the CSS size. */
export function prepare(canvas: HTMLCanvasElement): { ctx: CanvasRenderingContext2D; w: number; h: number } {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, canvas.clientWidth);
  const h = Math.max(1, canvas.clientHeight);
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const ctx = canvas.getContext("2d")!;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { ctx, w, h };
}

export const COLORS = {
  point: "#0b5cad", root: "#c2410c", edge: "#334155", allowed: "#64748b", forbidden: "#b91c1c",
  start: "#7c3aed", limit: "#16a34a", axis: "#94a3b8", text: "#1b1f24",
};

function arrow(ctx: CanvasRenderingContext2D, a: Point, b: Point, gap: number, head: number): void {
  const dx = b.x - a.x, dy = b.y - a.y;
  const d = Math.hypot(dx, dy);
  if (d < 2 * gap + 1) return;
  const ux = dx / d, uy = dy / d;
  const s = { x: a.x + ux * gap, y: a.y + uy * gap }, e = { x: b.x - ux * gap, y: b.y - uy * gap };
  ctx.beginPath();
  ctx.moveTo(s.x, s.y);
  ctx.lineTo(e.x, e.y);
  ctx.stroke();
  if (head > 0) {
    ctx.beginPath();
    ctx.moveTo(e.x, e.y);
    ctx.lineTo(e.x - ux * head - uy * head * 0.5, e.y - uy * head + ux * head * 0.5);
    ctx.lineTo(e.x - ux * head + uy * head * 0.5, e.y - uy * head - ux * head * 0.5);
    ctx.closePath();
    ctx.fill();
  }
}

export interface FormationPicture {
  targets: Point[];
  starts: Point[] | null;
  edges: Edge[];
  roots: number[];
  allowed: [number, number][];
  forbidden: [number, number][];
  selected: number | null;
}

export function drawFormation(canvas: HTMLCanvasElement, view: View, pic: FormationPicture): void {
  const { ctx, w, h } = prepare(canvas);
  view.width = w; view.height = h;
  ctx.clearRect(0, 0, w, h);
  const n = pic.targets.length;
  const big = n > 300;
  const r = big ? 1.8 : n > 60 ? 3.5 : 7;
  const P = pic.targets.map((p) => view.px(p));
  // allowed links (undirected), dashed
  ctx.setLineDash([5, 4]);
  ctx.strokeStyle = COLORS.allowed;
  ctx.lineWidth = 1;
  for (const [i, j] of pic.allowed) {
    if (i >= n || j >= n) continue;
    ctx.beginPath(); ctx.moveTo(P[i].x, P[i].y); ctx.lineTo(P[j].x, P[j].y); ctx.stroke();
  }
  ctx.setLineDash([]);
  // the designed graph: j → i, width by |weight|
  let wmax = 0;
  for (const e of pic.edges) wmax = Math.max(wmax, Math.hypot(e.re, e.im));
  ctx.strokeStyle = COLORS.edge;
  ctx.fillStyle = COLORS.edge;
  for (const e of pic.edges) {
    if (e.source >= n || e.target >= n) continue;
    const wt = wmax > 0 ? Math.hypot(e.re, e.im) / wmax : 1;
    ctx.lineWidth = big ? 0.5 : 0.8 + 2.7 * wt;
    ctx.globalAlpha = big ? 0.5 : 0.45 + 0.5 * wt;
    arrow(ctx, P[e.source], P[e.target], r + 2, big ? 0 : 8);
  }
  ctx.globalAlpha = 1;
  // forbidden links (directed), red
  ctx.strokeStyle = COLORS.forbidden;
  ctx.fillStyle = COLORS.forbidden;
  ctx.lineWidth = 2;
  ctx.setLineDash([3, 3]);
  for (const [s, t] of pic.forbidden) {
    if (s >= n || t >= n) continue;
    arrow(ctx, P[s], P[t], r + 2, 9);
    // a cross at the middle: this link may not be used
    const mx = (P[s].x + P[t].x) / 2, my = (P[s].y + P[t].y) / 2;
    ctx.setLineDash([]);
    ctx.beginPath();
    ctx.moveTo(mx - 5, my - 5); ctx.lineTo(mx + 5, my + 5); ctx.moveTo(mx + 5, my - 5); ctx.lineTo(mx - 5, my + 5);
    ctx.stroke();
    ctx.setLineDash([3, 3]);
  }
  ctx.setLineDash([]);
  // starting points
  if (pic.starts) {
    ctx.fillStyle = COLORS.start;
    for (const s of pic.starts) {
      const q = view.px(s);
      ctx.fillRect(q.x - r * 0.7, q.y - r * 0.7, r * 1.4, r * 1.4);
    }
  }
  // targets, roots ringed
  const roots = new Set(pic.roots);
  ctx.fillStyle = COLORS.point;
  if (big) {
    for (const q of P) ctx.fillRect(q.x - r, q.y - r, 2 * r, 2 * r);
  } else {
    for (let i = 0; i < n; i++) {
      ctx.beginPath(); ctx.arc(P[i].x, P[i].y, r, 0, 2 * Math.PI); ctx.fill();
    }
  }
  ctx.strokeStyle = COLORS.root;
  ctx.lineWidth = 2.5;
  for (const i of roots) {
    if (i >= n) continue;
    ctx.beginPath(); ctx.arc(P[i].x, P[i].y, r + 5, 0, 2 * Math.PI); ctx.stroke();
  }
  if (pic.selected !== null && pic.selected < n) {
    ctx.strokeStyle = "#f0a500"; ctx.lineWidth = 3;
    const q = P[pic.selected];
    ctx.beginPath(); ctx.arc(q.x, q.y, r + 8, 0, 2 * Math.PI); ctx.stroke();
  }
  if (n <= 60) {
    ctx.fillStyle = COLORS.text;
    ctx.font = "12px system-ui, sans-serif";
    for (let i = 0; i < n; i++) ctx.fillText(String(i), P[i].x + r + 2, P[i].y - r - 2);
  }
  if (roots.size > 0 && n > 0) {
    ctx.fillStyle = COLORS.root;
    ctx.font = "12px system-ui, sans-serif";
    ctx.fillText(`◯ root${roots.size > 1 ? "s" : ""}: ${[...roots].slice(0, 8).join(", ")}`, 8, h - 8);
  }
}

/** The closed loop's eigenvalues in the complex plane, the margin line Re = −margin dashed. */
export function drawEigenvalues(canvas: HTMLCanvasElement, re: Float64Array, im: Float64Array, margin: number | null): void {
  const { ctx, w, h } = prepare(canvas);
  ctx.clearRect(0, 0, w, h);
  const pts: Point[] = [{ x: 0, y: 0 }];
  for (let k = 0; k < re.length; k++) pts.push({ x: re[k], y: im[k] });
  if (margin !== null && Number.isFinite(margin)) pts.push({ x: -margin, y: 0 });
  const view = new View();
  view.fit(pts, w, h, 28);
  const o = view.px({ x: 0, y: 0 });
  ctx.strokeStyle = COLORS.axis; ctx.lineWidth = 1;
  ctx.beginPath(); ctx.moveTo(0, o.y); ctx.lineTo(w, o.y); ctx.moveTo(o.x, 0); ctx.lineTo(o.x, h); ctx.stroke();
  ctx.fillStyle = COLORS.text; ctx.font = "12px system-ui, sans-serif";
  ctx.fillText("Re", w - 22, o.y - 4); ctx.fillText("Im", o.x + 4, 12);
  if (margin !== null && Number.isFinite(margin)) {
    const m = view.px({ x: -margin, y: 0 });
    ctx.strokeStyle = COLORS.root; ctx.setLineDash([6, 4]); ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.moveTo(m.x, 0); ctx.lineTo(m.x, h); ctx.stroke(); ctx.setLineDash([]);
    ctx.fillStyle = COLORS.root;
    ctx.fillText(`Re = −${formatReal(margin)} (margin)`, Math.min(m.x + 4, w - 130), h - 8);
  }
  // the leftmost and the highest eigenvalue's coordinates as the scale
  let left = 0, top = 0;
  for (let k = 0; k < re.length; k++) { left = Math.min(left, re[k]); top = Math.max(top, Math.abs(im[k])); }
  ctx.fillStyle = COLORS.text;
  if (left < 0) {
    const q = view.px({ x: left, y: 0 });
    ctx.strokeStyle = COLORS.axis; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(q.x, o.y - 4); ctx.lineTo(q.x, o.y + 4); ctx.stroke();
    ctx.fillText(formatReal(left, 3), Math.max(2, q.x - 10), o.y + 16);
  }
  if (top > 0) {
    const q = view.px({ x: 0, y: top });
    ctx.fillText(`${formatReal(top, 3)}j`, o.x + 6, Math.max(12, q.y + 4));
  }
  ctx.fillStyle = COLORS.point;
  const r = re.length > 300 ? 2 : 4;
  for (let k = 0; k < re.length; k++) {
    const q = view.px({ x: re[k], y: im[k] });
    ctx.beginPath(); ctx.arc(q.x, q.y, r, 0, 2 * Math.PI); ctx.fill();
  }
}

export interface MotionPicture {
  targets: Point[];
  limit: Point[] | null;
  /** interleaved re, im of the current positions */
  positions: Float64Array;
  trails: Float64Array[] | null;
}

export function drawMotion(canvas: HTMLCanvasElement, view: View, pic: MotionPicture): void {
  const { ctx, w, h } = prepare(canvas);
  view.width = w; view.height = h;
  ctx.clearRect(0, 0, w, h);
  const n = pic.positions.length / 2;
  const r = n > 300 ? 1.6 : 4;
  if (pic.limit) {
    ctx.strokeStyle = COLORS.limit; ctx.lineWidth = 1.5;
    for (const p of pic.limit) {
      const q = view.px(p);
      if (n > 300) ctx.strokeRect(q.x - r - 1, q.y - r - 1, 2 * r + 2, 2 * r + 2);
      else { ctx.beginPath(); ctx.arc(q.x, q.y, r + 4, 0, 2 * Math.PI); ctx.stroke(); }
    }
  }
  if (pic.trails) {
    ctx.strokeStyle = "rgba(11, 92, 173, 0.35)"; ctx.lineWidth = 1;
    for (const t of pic.trails) {
      ctx.beginPath();
      for (let k = 0; k + 1 < t.length; k += 2) {
        const q = view.px({ x: t[k], y: t[k + 1] });
        if (k === 0) ctx.moveTo(q.x, q.y); else ctx.lineTo(q.x, q.y);
      }
      ctx.stroke();
    }
  }
  ctx.fillStyle = COLORS.point;
  const s = view.scale, cx = view.cx, cy = view.cy, hw = w / 2, hh = h / 2;
  for (let i = 0; i < n; i++) {
    const x = hw + (pic.positions[2 * i] - cx) * s, y = hh - (pic.positions[2 * i + 1] - cy) * s;
    ctx.fillRect(x - r, y - r, 2 * r, 2 * r);
  }
}

const esc = (s: string) => s.replace(/&/g, "&amp;").replace(/</g, "&lt;");

/** The formation and its graph as a standalone SVG document (the downloadable figure). */
export function svgFigure(pic: FormationPicture, title: string): string {
  const W = 640, H = 480;
  const view = new View();
  view.fit(pic.targets, W, H, 40);
  const n = pic.targets.length;
  const P = pic.targets.map((p) => view.px(p));
  const f = (x: number) => x.toFixed(1);
  let wmax = 0;
  for (const e of pic.edges) wmax = Math.max(wmax, Math.hypot(e.re, e.im));
  const out: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" role="img">`,
    `<title>${esc(title)}</title>`,
    `<defs><marker id="a" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" markerHeight="7" orient="auto"><path d="M0,0L10,5L0,10z" fill="${COLORS.edge}"/></marker></defs>`,
    `<rect width="${W}" height="${H}" fill="#ffffff"/>`,
  ];
  const r = n > 60 ? 3 : 6;
  for (const e of pic.edges) {
    if (e.source >= n || e.target >= n) continue;
    const a = P[e.source], b = P[e.target];
    const d = Math.hypot(b.x - a.x, b.y - a.y) || 1;
    const ux = (b.x - a.x) / d, uy = (b.y - a.y) / d;
    const wt = wmax > 0 ? Math.hypot(e.re, e.im) / wmax : 1;
    out.push(`<line x1="${f(a.x + ux * (r + 2))}" y1="${f(a.y + uy * (r + 2))}" x2="${f(b.x - ux * (r + 2))}" y2="${f(b.y - uy * (r + 2))}" stroke="${COLORS.edge}" stroke-width="${(0.8 + 2.2 * wt).toFixed(2)}" marker-end="url(#a)"><title>${e.source} → ${e.target}: ${esc(formatComplex(e.re, e.im))}</title></line>`);
  }
  const roots = new Set(pic.roots);
  for (let i = 0; i < n; i++) {
    out.push(`<circle cx="${f(P[i].x)}" cy="${f(P[i].y)}" r="${r}" fill="${COLORS.point}"/>`);
    if (roots.has(i)) out.push(`<circle cx="${f(P[i].x)}" cy="${f(P[i].y)}" r="${r + 5}" fill="none" stroke="${COLORS.root}" stroke-width="2.5"/>`);
    if (n <= 60) out.push(`<text x="${f(P[i].x + r + 2)}" y="${f(P[i].y - r - 2)}" font-family="sans-serif" font-size="12">${i}</text>`);
  }
  out.push(`<text x="8" y="${H - 8}" font-family="sans-serif" font-size="12">${esc(title)}</text>`, "</svg>");
  return out.join("\n") + "\n";
}
