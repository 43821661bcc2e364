// Complex numbers the way the paper writes them: 1 + 2j, −j, 0.5j (never Python's 1j).

export interface C {
  re: number;
  im: number;
}

/** A real number with at most `digits` significant digits, trailing zeros trimmed. */
export function formatReal(x: number, digits = 4): string {
  if (!Number.isFinite(x)) return String(x);
  if (x === 0 || Math.abs(x) < 1e-12) return "0";
  const a = Math.abs(x);
  let s: string;
  if (a >= 1e-4 && a < 1e6) {
    s = Number(x.toPrecision(digits)).toString();
  } else {
    s = x.toExponential(digits - 1).replace(/\.?0+e/, "e");
  }
  return s.replace("-", "−");
}

/** `re + im j` as the paper prints it: 1 + 2j, −j, 0.5j, 3. */
export function formatComplex(re: number, im: number, digits = 4): string {
  const r = formatReal(re, digits);
  const i = formatReal(Math.abs(im), digits);
  const imZero = i === "0";
  if (imZero) return r;
  const unit = i === "1" ? "j" : `${i}j`;
  if (r === "0") return im < 0 ? `−${unit}` : unit;
  return `${r} ${im < 0 ? "−" : "+"} ${unit}`;
}

/** The same, with ASCII signs and full precision: what an input field holds. */
export function editComplex(re: number, im: number): string {
  const s = (x: number) => String(Number(x.toPrecision(12)));
  if (im === 0) return s(re);
  const unit = Math.abs(im) === 1 ? "j" : `${s(Math.abs(im))}j`;
  if (re === 0) return im < 0 ? `-${unit}` : unit;
  return `${s(re)} ${im < 0 ? "-" : "+"} ${unit}`;
}

/**
 * Parses a complex number typed by a person: `1+2j`, `1 - j`, `-2.5e-3j`, `(3+4i)`, `−j`.
 * Throws an Error that says what was wrong.
 */
export function parseComplex(text: string): C {
  const s = text.trim().replace(/[−–]/g, "-").replace(/\s+/g, "").replace(/^\((.*)\)$/, "$1");
  if (s === "") throw new Error("empty: type a number such as 1, -0.5, 2j or 1 + 2j");
  // split into signed terms at + or - that do not follow an exponent's e
  const terms: string[] = [];
  let start = 0;
  for (let k = 1; k < s.length; k++) {
    const ch = s[k];
    if ((ch === "+" || ch === "-") && !/[eE]/.test(s[k - 1])) {
      terms.push(s.slice(start, k));
      start = k;
    }
  }
  terms.push(s.slice(start));
  let re = 0;
  let im = 0;
  let seenRe = false;
  let seenIm = false;
  for (const term of terms) {
    const imaginary = /[jJiI]$/.test(term);
    const body = imaginary ? term.slice(0, -1) : term;
    const coef = body === "" || body === "+" ? 1 : body === "-" ? -1 : Number(body);
    if (!/^[+-]?(\d+\.?\d*|\.\d+)?([eE][+-]?\d+)?$/.test(body) || !Number.isFinite(coef)) {
      throw new Error(`"${text}" is not a number: write it as 1, -0.5, 2j or 1 + 2j`);
    }
    if (imaginary) {
      if (seenIm) throw new Error(`"${text}" has two imaginary parts`);
      im = coef;
      seenIm = true;
    } else {
      if (seenRe) throw new Error(`"${text}" has two real parts`);
      re = coef;
      seenRe = true;
    }
  }
  return { re, im };
}

/** Parses a real number; throws an Error naming the field. */
export function parseReal(text: string, name: string): number {
  const x = Number(text.trim().replace(/[−–]/g, "-"));
  if (text.trim() === "" || !Number.isFinite(x)) {
    throw new Error(`${name}: "${text}" is not a number`);
  }
  return x;
}
