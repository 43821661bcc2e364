// The few Node globals the scripts use (instead of all of @types/node, which
// triples the type-check time).
declare const process: { argv: string[]; exit(code?: number): never };
declare const Buffer: { from(data: string, encoding: "base64"): Uint8Array };
