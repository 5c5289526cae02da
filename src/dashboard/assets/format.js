// Small helpers for the pages: escaping, numbers, times, downloads.

export function esc(v) {
  return String(v ?? "").replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]);
}

/** A number with `digits` significant digits; "–" when absent. */
export function num(v, digits = 4) {
  if (v === null || v === undefined || !Number.isFinite(Number(v))) return "–";
  const x = Math.abs(Number(v)) < 1e-12 ? 0 : Number(v);
  if (x !== 0 && (Math.abs(x) >= 1e6 || Math.abs(x) < 1e-3)) return x.toExponential(digits - 1);
  return Number(x.toPrecision(digits)).toString();
}

/** N·m shown in kN·m. */
export function kNm(v, digits = 5) {
  return v === null || v === undefined ? "–" : num(Number(v) / 1000, digits);
}

/** A fraction shown in percent. */
export function pct(v, digits = 3) {
  return v === null || v === undefined ? "–" : `${num(Number(v) * 100, digits)} %`;
}

/** A timestamp (Unix milliseconds or an RFC 3339 string) in the reader's local time. */
export function when(v) {
  if (v === null || v === undefined || v === "") return "–";
  const d = new Date(v);
  return Number.isNaN(d.getTime()) ? String(v) : d.toLocaleString();
}

/** Milliseconds since the epoch of a timestamp of either form. */
export function millis(v) {
  return new Date(v).getTime();
}

export function duration(seconds) {
  if (!Number.isFinite(seconds) || seconds < 0) return "–";
  if (seconds < 90) return `${Math.round(seconds)} s`;
  if (seconds < 5400) return `${Math.round(seconds / 60)} min`;
  return `${(seconds / 3600).toFixed(1)} h`;
}

/** Offers `text` as a file download. */
export function download(name, type, text) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** The issues of an API error as a table of JSON paths, what was expected and what was found. */
export function errorBox(e) {
  const rows = (e.issues || [])
    .map((i) => `<tr><td><code class="path">${esc(i.path)}</code></td><td>${esc(i.code)}</td><td>${esc(i.expected)}</td><td>${esc(i.found)}</td></tr>`)
    .join("");
  const table = rows
    ? `<table class="issues"><thead><tr><th>JSON path</th><th>code</th><th>expected</th><th>found</th></tr></thead><tbody>${rows}</tbody></table>`
    : e.path ? `<p>at <code class="path">${esc(e.path)}</code></p>` : "";
  return `<div class="error" role="alert"><p><strong>${esc(e.code || "error")}</strong>: ${esc(e.message)}</p>${table}</div>`;
}
