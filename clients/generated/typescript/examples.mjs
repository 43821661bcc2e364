// Posts every paper example of GET /v1/examples through the typed client
// (openapi-fetch over schema.d.ts) and prints [{name, status, answer | error}]
// as JSON, for tests/clients/test_generators.py.  Usage: node examples.mjs URL
import { createDesignerClient } from "./client.mjs";

const baseUrl = process.argv[2] ?? "http://127.0.0.1:8000";
const client = createDesignerClient(baseUrl);

const listed = await client.GET("/v1/examples");
if (listed.data === undefined) {
  console.error(`GET /v1/examples failed with ${listed.response.status}`);
  process.exit(1);
}
/** @type {{ name: string, status: number, answer?: unknown, error?: unknown }[]} */
const out = [];
for (const example of listed.data.examples) {
  // each example names its endpoint; the body is that endpoint's request model
  const post = /** @type {(path: string, init: { body: unknown }) => Promise<{ data?: unknown, error?: unknown, response: Response }>} */ (
    /** @type {unknown} */ (client.POST)
  );
  const { data, error, response } = await post(example.endpoint, { body: example.body });
  out.push({ name: example.name, status: response.status, answer: data, error });
}
console.log(JSON.stringify(out));
