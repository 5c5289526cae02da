// Calls to /v1 with the tab's API key (sessionStorage: kept for this tab only).

const KEY = "flexloads.key";

export function apiKey() {
  return sessionStorage.getItem(KEY) || "";
}

export function setApiKey(key) {
  if (key) sessionStorage.setItem(KEY, key);
  else sessionStorage.removeItem(KEY);
}

/** An answer other than 2xx, with the API's error object (code, message, path, issues). */
export class ApiError extends Error {
  constructor(status, body) {
    const e = body && body.error ? body.error : { message: String(body) };
    super(e.message || `HTTP ${status}`);
    this.status = status;
    this.code = e.code;
    this.path = e.path;
    this.issues = e.issues || [];
  }
}

function headers(extra) {
  const h = Object.assign({}, extra);
  const key = apiKey();
  if (key) h.Authorization = `Bearer ${key}`;
  return h;
}

/** GET (or POST with `body`, a string or a value sent as JSON) and the parsed JSON answer. */
export async function api(path, { method = "GET", body } = {}) {
  const init = { method, headers: headers() };
  if (body !== undefined) {
    init.headers["Content-Type"] = "application/json";
    init.body = typeof body === "string" ? body : JSON.stringify(body);
  }
  const r = await fetch(path, init);
  const text = await r.text();
  let v;
  try {
    v = JSON.parse(text);
  } catch {
    v = text;
  }
  if (!r.ok) throw new ApiError(r.status, v);
  return v;
}

/** The plain text of a GET (e.g. /metrics). */
export async function apiText(path) {
  const r = await fetch(path, { headers: headers() });
  if (!r.ok) throw new ApiError(r.status, await r.text());
  return r.text();
}

/**
 * Reads a server-sent event stream with the key in a header (EventSource cannot send one):
 * calls `onEvent(name, data)` per event until the stream ends or `signal` aborts.
 */
export async function streamEvents(path, onEvent, signal) {
  const r = await fetch(path, { headers: headers({ Accept: "text/event-stream" }), signal });
  if (!r.ok) throw new ApiError(r.status, await r.text());
  const reader = r.body.getReader();
  const decoder = new TextDecoder();
  let buffer = "";
  for (;;) {
    const { value, done } = await reader.read();
    if (done) return;
    buffer += decoder.decode(value, { stream: true });
    let cut;
    while ((cut = buffer.indexOf("\n\n")) >= 0) {
      const block = buffer.slice(0, cut);
      buffer = buffer.slice(cut + 2);
      let name = "message";
      const data = [];
      for (const line of block.split("\n")) {
        if (line.startsWith("event:")) name = line.slice(6).trim();
        else if (line.startsWith("data:")) data.push(line.slice(5).trimStart());
      }
      if (data.length) {
        let v;
        try {
          v = JSON.parse(data.join("\n"));
        } catch {
          v = data.join("\n");
        }
        onEvent(name, v);
      }
    }
  }
}
