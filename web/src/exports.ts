// Keep and share: the design as JSON and CSV, a Python snippet, downloads.
import type { S } from "./api";
import type { Request, State } from "./model";
import { formatComplex } from "./numbers";
import { entries } from "./wire";

/** Starts a download of `text` (or a Blob) named `name`. */
export function download(name: string, data: string | Blob, type = "text/plain"): void {
  const blob = typeof data === "string" ? new Blob([data], { type }) : data;
  const url = URL.createObjectURL(blob);
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  window.setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** The request and the answer, as one JSON document. */
export function designJson(req: Request, answer: unknown): string {
  return JSON.stringify({ endpoint: req.endpoint, request: req.body, response: answer }, null, 1) + "\n";
}

/**
 * Per-robot gains: robot i's input is u_i = Σ_j F[i, j] x_j.  A complex gain g acting on a
 * planar position x = p_x + j p_y is, in real coordinates, the 2×2 block [[Re g, −Im g], [Im g, Re g]].
 */
export function perRobotCsv(gain: S["MatrixOut"], st: State): string {
  const e = entries(gain);
  const rows: string[] = [
    "robot,listens_to,gain,gain_re,gain_im,k_xx,k_xy,k_yx,k_yy,robot_a,robot_b,target_re,target_im",
  ];
  const order = Array.from(e.row.keys()).sort((p, q) => e.row[p] - e.row[q] || e.col[p] - e.col[q]);
  for (const k of order) {
    const i = e.row[k], j = e.col[k], re = e.re[k], im = e.im[k];
    const agent = st.agents[i];
    rows.push([
      i, j, `"${formatComplex(re, im, 12).replace(/−/g, "-")}"`, re, im, re, -im, im, re,
      agent ? agent.a : "", agent ? agent.b : "", agent ? agent.f.re : "", agent ? agent.f.im : "",
    ].join(","));
  }
  return rows.join("\n") + "\n";
}

/** A Python snippet that makes the same design with the project's client. */
export function pythonSnippet(req: Request, origin: string, needsKey: boolean): string {
  const body = JSON.stringify(req.body);
  const key = needsKey ? ', api_key=os.environ["FORMATION_API_KEY"]' : "";
  return [
    "# Reproduces the design of the formation-designer page with the project's Python client.",
    needsKey ? "import json\nimport os" : "import json",
    "",
    "from formation_client import DesignerClient",
    "",
    `body = json.loads(r"""${body}""")`,
    "",
    `with DesignerClient("${origin}"${key}) as client:`,
    `    design = client.post("${req.endpoint}", body)`,
    "",
    "print(design.verification)",
    "print(design.gain)",
    "",
  ].join("\n");
}
