// Every call of the page goes through the committed generated TypeScript client
// (clients/generated/typescript: openapi-fetch typed by schema.d.ts).
import { createDesignerClient } from "../../clients/generated/typescript/client.mjs";
import type { components } from "../../clients/generated/typescript/schema";

export type S = components["schemas"];
export type DesignEndpoint = NonNullable<S["SimulateRequest"]["design"]>["endpoint"];

const client = createDesignerClient(window.location.origin);

/** The API key, kept for this browser tab only (never in the URL). */
let apiKey = sessionStorage.getItem("formation-designer-key") ?? "";

export function setApiKey(key: string): void {
  apiKey = key.trim();
  if (apiKey) sessionStorage.setItem("formation-designer-key", apiKey);
  else sessionStorage.removeItem("formation-designer-key");
}

export function getApiKey(): string {
  return apiKey;
}

function headers(): Record<string, string> {
  return apiKey ? { Authorization: `Bearer ${apiKey}` } : {};
}

/** A failed call, said for a person: what went wrong and what to change. */
export class ApiError extends Error {
  constructor(message: string, readonly status: number) {
    super(message);
  }
}

/** The time limit of one request (the jobs API will replace it for long designs). */
export const TIME_LIMIT_MS = 120_000;

let current: AbortController | null = null;
let onBusy: (busy: boolean, what: string) => void = () => undefined;

export function setBusyListener(f: (busy: boolean, what: string) => void): void {
  onBusy = f;
}

/** Cancels the request in flight, if any. */
export function cancel(): void {
  current?.abort(new DOMException("cancelled", "AbortError"));
}

interface Outcome<T> {
  data?: T;
  error?: unknown;
  response: Response;
}

function explain(status: number, error: unknown): string {
  if (status === 401) {
    return "This server needs an API key: type it in the “API key” field at the top and try again.";
  }
  if (status === 403) return "The API key was refused: check it in the “API key” field.";
  if (status === 413) return "The request is too large for this server: use fewer agents.";
  if (typeof error === "object" && error !== null) {
    const e = error as { detail?: unknown; title?: string };
    if (Array.isArray(e.detail)) {
      // FastAPI's validation errors: a location and a message each
      return e.detail
        .map((d: { loc?: unknown[]; msg?: string }) => {
          const where = (d.loc ?? []).filter((p) => p !== "body").join(".");
          return `${where ? where + ": " : ""}${(d.msg ?? "").replace(/^Value error, /, "")}`;
        })
        .join("\n");
    }
    if (typeof e.detail === "string") return e.detail;
    if (e.title) return e.title;
  }
  return `The server answered ${status}.`;
}

async function run<T>(what: string, call: (signal: AbortSignal) => Promise<Outcome<T>>): Promise<T> {
  cancel();
  const controller = new AbortController();
  current = controller;
  const timer = window.setTimeout(
    () => controller.abort(new DOMException("time limit", "TimeoutError")),
    TIME_LIMIT_MS,
  );
  onBusy(true, what);
  try {
    const { data, error, response } = await call(controller.signal);
    if (data === undefined) throw new ApiError(explain(response.status, error), response.status);
    return data;
  } catch (e) {
    if (e instanceof ApiError) throw e;
    const reason = controller.signal.reason as DOMException | undefined;
    if (controller.signal.aborted && reason?.name === "TimeoutError") {
      throw new ApiError(
        `${what} took longer than ${TIME_LIMIT_MS / 1000} s and was stopped: use fewer agents or a simpler topology.`,
        0,
      );
    }
    if (controller.signal.aborted) throw new ApiError(`${what} was cancelled.`, 0);
    throw new ApiError(`${what} failed: the server could not be reached (${String(e)}).`, 0);
  } finally {
    window.clearTimeout(timer);
    if (current === controller) current = null;
    onBusy(false, what);
  }
}

export function examples(): Promise<S["ExampleList"]> {
  return run("Loading the paper's examples", (signal) =>
    client.GET("/v1/examples", { headers: headers(), signal }));
}

export function health(): Promise<S["HealthOut"]> {
  return run("Checking the server", (signal) => client.GET("/health", { signal }));
}

export type Design = S["DesignResponse"];

/** POSTs a design body to its endpoint. */
export function design(endpoint: DesignEndpoint, body: Record<string, unknown>): Promise<Design> {
  const what = "Designing";
  const init = (signal: AbortSignal) => ({ headers: headers(), signal });
  switch (endpoint) {
    case "/v1/formations":
      return run(what, (s) => client.POST("/v1/formations", { body: body as S["FormationRequest"], ...init(s) }));
    case "/v1/formations/rigid":
      return run(what, (s) => client.POST("/v1/formations/rigid", { body: body as S["RigidRequest"], ...init(s) }));
    case "/v1/formations/circular":
      return run(what, (s) =>
        client.POST("/v1/formations/circular", { body: body as S["CircularRequest"], ...init(s) }));
    case "/v1/hierarchical":
      return run(what, (s) => client.POST("/v1/hierarchical", { body: body as S["HierarchicalRequest"], ...init(s) }));
    case "/v1/topology/design":
      return run("Running the convex design", (s) =>
        client.POST("/v1/topology/design", { body: body as S["TopologyDesignRequest"], ...init(s) }));
    case "/v1/assign":
      return run(what, async (s) => {
        const out = await client.POST("/v1/assign", { body: body as S["AssignRequest"], ...init(s) });
        return out as Outcome<Design>;
      });
  }
}

export function repair(body: S["RepairRequest"]): Promise<S["RepairResponse"]> {
  return run("Repairing", (signal) => client.POST("/v1/repair", { body, headers: headers(), signal }));
}

export function simulate(body: S["SimulateRequest"]): Promise<S["SimulateResponse"]> {
  return run("Simulating", (signal) => client.POST("/v1/simulate", { body, headers: headers(), signal }));
}

/** The OpenAPI document (open without a key): which endpoints and options this server has. */
export async function openapiDocument(): Promise<Record<string, unknown>> {
  // not an operation of the API, so not in the typed client: a plain same-origin GET
  const r = await fetch("/openapi.json");
  if (!r.ok) throw new ApiError(`The OpenAPI document could not be read (${r.status}).`, r.status);
  return (await r.json()) as Record<string, unknown>;
}
