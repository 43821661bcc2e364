// The answer in words and tables: the verification, the gain matrix, the per-robot table.
import type { Design, S } from "./api";
import type { Request, State } from "./model";
import { formatComplex, formatReal } from "./numbers";
import { entries } from "./wire";

type Shown = { req: Request; answer: Design | S["RepairResponse"] } | null;

const esc = (s: string) => s.replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;");

export function renderVerification(box: HTMLElement, shown: Shown, st: State): void {
  if (!shown) {
    box.innerHTML = '<p class="notes">No design yet: choose the problem and press “Design”.</p>';
    return;
  }
  const v = shown.answer.verification;
  const g = shown.answer.graph;
  const verdict = v.converges === true ? '<span class="ok">yes</span>'
    : v.converges === false ? '<span class="bad">no</span>' : "not a formation problem";
  const repaired = "change" in shown.answer
    ? `<dt>repair</dt><dd>${esc(shown.answer.method)}: ‖F̂ − F‖ = ${formatReal(shown.answer.change)}</dd>` : "";
  const roots = g.source_components.flat();
  box.innerHTML = `<dl>
    <dt>converges</dt><dd id="converges">${verdict}</dd>
    <dt>margin</dt><dd>${v.margin === null || v.margin === undefined ? "n/a" : formatReal(v.margin)}</dd>
    <dt>residual</dt><dd>${formatReal(v.residual, 3)}</dd>
    ${v.formation_residual === null || v.formation_residual === undefined ? "" : `<dt>formation residual</dt><dd>${formatReal(v.formation_residual, 3)}</dd>`}
    <dt>graph</dt><dd>${esc(g.kind)}, ${g.edges.length} edges, ${roots.length === 1 ? "root" : "roots"} ${roots.slice(0, 12).join(", ")}${roots.length > 12 ? "…" : ""}${g.has_spanning_tree ? ", spanning tree" : ""}</dd>
    <dt>agents</dt><dd>${g.n}${g.n > st.agents.length ? " (with the target)" : ""}</dd>
    ${repaired}
    ${(v.notes ?? []).length ? `<dt>notes</dt><dd>${(v.notes ?? []).map(esc).join("<br>")}</dd>` : ""}
  </dl>`;
}

const MATRIX_LIMIT = 16;
const ROBOT_LIMIT = 200;

export function renderGain(matrixBox: HTMLElement, robotsBox: HTMLElement, shown: Shown, st: State): void {
  if (!shown) {
    matrixBox.innerHTML = "";
    robotsBox.innerHTML = "";
    return;
  }
  const e = entries(shown.answer.gain);
  if (e.rows <= MATRIX_LIMIT && e.cols <= MATRIX_LIMIT) {
    const cell = Array.from({ length: e.rows }, () => new Array<string>(e.cols).fill("0"));
    for (let k = 0; k < e.row.length; k++) cell[e.row[k]][e.col[k]] = formatComplex(e.re[k], e.im[k], 3);
    const head = Array.from({ length: e.cols }, (_, j) => `<th scope="col">${j}</th>`).join("");
    const body = cell.map((r, i) => `<tr><th scope="row">${i}</th>${r.map((c) => `<td>${c}</td>`).join("")}</tr>`).join("");
    matrixBox.innerHTML = `<table id="gain-matrix"><caption class="notes">The gain F (${e.rows}×${e.cols}): u = F x</caption><thead><tr><td></td>${head}</tr></thead><tbody>${body}</tbody></table>`;
  } else {
    matrixBox.innerHTML = `<p class="notes">The gain F is ${e.rows}×${e.cols} with ${e.row.length} nonzero entries: download the CSV for all of them.</p>`;
  }
  const byRobot = new Map<number, string[]>();
  const own = new Map<number, string>();
  for (let k = 0; k < e.row.length; k++) {
    const i = e.row[k], j = e.col[k];
    const text = formatComplex(e.re[k], e.im[k], 4);
    if (i === j) own.set(i, text);
    else {
      if (!byRobot.has(i)) byRobot.set(i, []);
      byRobot.get(i)!.push(`${text} · x<sub>${j}</sub>`);
    }
  }
  const rows: string[] = [];
  const m = Math.min(e.rows, ROBOT_LIMIT);
  for (let i = 0; i < m; i++) {
    const a = st.agents[i];
    const listens = byRobot.get(i);
    rows.push(`<tr><th scope="row">${i}</th><td>${a ? formatComplex(a.f.re, a.f.im) : "target"}</td><td>${own.get(i) ?? "0"}</td><td class="left">${listens ? listens.join(" + ") : "nobody (a root)"}</td></tr>`);
  }
  robotsBox.innerHTML = `<table id="robots-table"><caption class="notes">Per robot: u<sub>i</sub> = F<sub>ii</sub> x<sub>i</sub> + Σ F<sub>ij</sub> x<sub>j</sub>${e.rows > m ? ` (the first ${m} of ${e.rows})` : ""}</caption>
    <thead><tr><th scope="col">robot</th><th scope="col">target</th><th scope="col">own gain F<sub>ii</sub></th><th scope="col">listens to</th></tr></thead><tbody>${rows.join("")}</tbody></table>`;
}
