// The wire forms of the answers (dense, coo, binary base64) decoded in the browser.
// (The generated client's decodeMatrix reads base64 with Node's Buffer; this is the
// browser's twin, with atob.)
import type { components } from "../../clients/generated/typescript/schema";

type S = components["schemas"];
type Binary = S["BinaryArray"];

function isBinary(x: unknown): x is Binary {
  return typeof x === "object" && x !== null && "base64" in x;
}

function bytesOf(b: Binary): ArrayBuffer {
  const text = atob(b.base64);
  const bytes = new Uint8Array(text.length);
  for (let k = 0; k < text.length; k++) bytes[k] = text.charCodeAt(k);
  return bytes.buffer;
}

/** Real numbers from a JSON list or a float64/int64 binary array. */
export function realArray(x: number[] | Binary | undefined | null): Float64Array {
  if (x === undefined || x === null) return new Float64Array(0);
  if (!isBinary(x)) return Float64Array.from(x);
  const buf = bytesOf(x);
  if (x.dtype === "int64") {
    const ints = new BigInt64Array(buf);
    return Float64Array.from(ints, (v) => Number(v));
  }
  return new Float64Array(buf);
}

/** A complex vector as two Float64Arrays. */
export interface CVec {
  re: Float64Array;
  im: Float64Array;
}

export function vector(v: S["VectorOut"] | S["VectorInput"] | null | undefined): CVec {
  if (v === null || v === undefined) return { re: new Float64Array(0), im: new Float64Array(0) };
  if (Array.isArray(v)) return { re: Float64Array.from(v), im: new Float64Array(v.length) };
  if (isBinary(v)) {
    const vals = new Float64Array(bytesOf(v));
    if (v.dtype !== "complex128") return { re: vals, im: new Float64Array(vals.length) };
    const n = vals.length / 2;
    const re = new Float64Array(n);
    const im = new Float64Array(n);
    for (let k = 0; k < n; k++) {
      re[k] = vals[2 * k];
      im[k] = vals[2 * k + 1];
    }
    return { re, im };
  }
  return { re: Float64Array.from(v.re), im: Float64Array.from(v.im) };
}

/** A complex matrix as its stored entries (row, col, re, im) and its shape. */
export interface Entries {
  rows: number;
  cols: number;
  row: Int32Array;
  col: Int32Array;
  re: Float64Array;
  im: Float64Array;
}

export function entries(m: S["MatrixOut"]): Entries {
  if (isBinary(m)) {
    const [rows, cols] = m.shape;
    const vals = new Float64Array(bytesOf(m));
    const row: number[] = [], col: number[] = [], re: number[] = [], im: number[] = [];
    for (let i = 0; i < rows; i++) {
      for (let j = 0; j < cols; j++) {
        const k = 2 * (i * cols + j);
        if (vals[k] !== 0 || vals[k + 1] !== 0) {
          row.push(i); col.push(j); re.push(vals[k]); im.push(vals[k + 1]);
        }
      }
    }
    return pack(rows, cols, row, col, re, im);
  }
  if (m.format === "coo") {
    const [rows, cols] = m.shape;
    const re = realArray(m.re);
    const im = m.im === undefined ? new Float64Array(re.length) : realArray(m.im);
    return {
      rows, cols,
      row: Int32Array.from(realArray(m.row)),
      col: Int32Array.from(realArray(m.col)),
      re, im,
    };
  }
  const rows = m.re.length;
  const cols = rows ? m.re[0].length : 0;
  const row: number[] = [], col: number[] = [], re: number[] = [], im: number[] = [];
  for (let i = 0; i < rows; i++) {
    for (let j = 0; j < cols; j++) {
      if (m.re[i][j] !== 0 || m.im[i][j] !== 0) {
        row.push(i); col.push(j); re.push(m.re[i][j]); im.push(m.im[i][j]);
      }
    }
  }
  return pack(rows, cols, row, col, re, im);
}

function pack(rows: number, cols: number, row: number[], col: number[], re: number[], im: number[]): Entries {
  return {
    rows, cols,
    row: Int32Array.from(row), col: Int32Array.from(col),
    re: Float64Array.from(re), im: Float64Array.from(im),
  };
}

/** A samples × agents complex128 matrix (a trajectory) as interleaved re, im per sample. */
export interface Frames {
  samples: number;
  agents: number;
  /** values[2 * (k * agents + i)] = Re x_i(t_k), the next entry Im */
  values: Float64Array;
}

export function frames(m: S["MatrixOut"]): Frames {
  if (isBinary(m)) {
    const [samples, agents] = m.shape;
    return { samples, agents, values: new Float64Array(bytesOf(m)) };
  }
  const e = entries(m);
  const values = new Float64Array(2 * e.rows * e.cols);
  for (let k = 0; k < e.row.length; k++) {
    const at = 2 * (e.row[k] * e.cols + e.col[k]);
    values[at] += e.re[k];
    values[at + 1] += e.im[k];
  }
  return { samples: e.rows, agents: e.cols, values };
}
