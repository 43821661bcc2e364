// Builds the page into service/static/web (committed: `make serve` needs no node).
// Deterministic: the same sources give the same bytes (no timestamps, no source maps
// with absolute paths); tests/web/test_build.py rebuilds into a temporary folder and compares.
// Usage: node build.mjs [output folder]
import { build } from "esbuild";
import { copyFileSync, mkdirSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const out = resolve(process.argv[2] ?? join(here, "..", "service", "static", "web"));
mkdirSync(out, { recursive: true });

await build({
  entryPoints: [join(here, "src", "main.ts")],
  bundle: true,
  format: "esm",
  target: "es2022",
  platform: "browser",
  outfile: join(out, "app.js"),
  minify: true,
  legalComments: "none",
  charset: "utf8",
  logLevel: "warning",
  banner: { js: "// formation-designer page: built from web/src by `npm run build` (esbuild); do not edit." },
});
for (const name of ["index.html", "style.css"]) copyFileSync(join(here, "src", name), join(out, name));
