// A typed fetch client of the formation-designer API: openapi-fetch over the
// types that openapi-typescript generated from openapi/openapi.json (schema.d.ts).
// Plain JavaScript with JSDoc types, so Node runs it as is and `npm run check`
// (tsc --checkJs) verifies every call against the generated types.
import createClient from "openapi-fetch";

/** @typedef {import("./schema.js").paths} paths */
/** @typedef {import("./schema.js").components["schemas"]} schemas */

/**
 * @param {string} baseUrl e.g. "http://127.0.0.1:8000"
 * @returns {import("openapi-fetch").Client<paths>}
 */
export function createDesignerClient(baseUrl) {
  return createClient({ baseUrl });
}

/**
 * A complex matrix of an answer (dense, coo or binary) as [re, im] nested arrays.
 * @param {schemas["MatrixOut"]} m
 * @returns {{ re: number[][], im: number[][] }}
 */
export function decodeMatrix(m) {
  if ("base64" in m) {
    const bytes = Buffer.from(m.base64, "base64");
    const values = new Float64Array(bytes.buffer, bytes.byteOffset, bytes.length / 8);
    const [rows, cols] = m.shape;
    /** @type {number[][]} */
    const re = [];
    /** @type {number[][]} */
    const im = [];
    for (let i = 0; i < rows; i++) {
      re.push([]); im.push([]);
      for (let j = 0; j < cols; j++) {
        re[i].push(values[2 * (i * cols + j)]);
        im[i].push(values[2 * (i * cols + j) + 1]);
      }
    }
    return { re, im };
  }
  if (m.format === "coo") {
    const [rows, cols] = m.shape;
    const re = Array.from({ length: rows }, () => new Array(cols).fill(0));
    const im = Array.from({ length: rows }, () => new Array(cols).fill(0));
    const list = (/** @type {any} */ a) => /** @type {number[]} */ (Array.isArray(a) ? a : []);
    const row = list(m.row), col = list(m.col), vr = list(m.re), vi = list(m.im);
    for (let k = 0; k < row.length; k++) {
      re[row[k]][col[k]] += vr[k];
      im[row[k]][col[k]] += vi[k];
    }
    return { re, im };
  }
  return { re: m.re, im: m.im };
}
