// Posts the paper's square formation (Example 1(i)) to a live server and checks
// the returned gain against the closed loop printed in the paper (Section IV.A),
// to four decimals.  Usage: node square.mjs http://127.0.0.1:8000
import { createDesignerClient, decodeMatrix } from "./client.mjs";

const baseUrl = process.argv[2] ?? "http://127.0.0.1:8000";
const client = createDesignerClient(baseUrl);

// f = (1, j, −1, −j); eigenvector columns f, (1,1,0,0), (0,1,1,0), (0,0,1,0)
/** @type {import("./schema.js").components["schemas"]["AssignRequest"]} */
const body = {
  A: [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]],
  B: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
  eigenvalues: [0, -1, -2, -3],
  eigenvectors: {
    format: "dense",
    re: [[1, 1, 0, 0], [0, 1, 1, 0], [-1, 0, 1, 1], [0, 0, 0, 0]],
    im: [[0, 0, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0], [-1, 0, 0, 0]],
  },
};
// the paper's F₁ = M for A = 0, B = I
const expected = {
  re: [[-1, 0, 0, 0], [1, -2, 0, -2], [-1, 1, -3, 1], [0, 0, 0, 0]],
  im: [[0, 0, 0, 1], [0, 0, 0, -1], [0, 0, 0, -2], [0, 0, 0, 0]],
};

const { data, error, response } = await client.POST("/v1/assign", { body });
if (error !== undefined || data === undefined) {
  console.error(`POST /v1/assign failed with ${response.status}:`, JSON.stringify(error));
  process.exit(1);
}
const gain = decodeMatrix(data.gain);
let worst = 0;
for (let i = 0; i < 4; i++) {
  for (let j = 0; j < 4; j++) {
    worst = Math.max(worst, Math.abs(gain.re[i][j] - expected.re[i][j]),
                     Math.abs(gain.im[i][j] - expected.im[i][j]));
  }
}
const ok = worst <= 5e-5 && data.graph.roots.length === 1 && data.graph.roots[0] === 3;
console.log(JSON.stringify({
  ok,
  max_abs_error: worst,
  roots: data.graph.roots,
  edges: data.graph.edges.map((e) => [e.source, e.target]),
  residual: data.verification.residual,
}));
process.exit(ok ? 0 : 1);
