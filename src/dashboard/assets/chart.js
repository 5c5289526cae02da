// SVG figures: line charts and horizontal bar charts with ticks on round numbers, a unit on
// every axis and the legend outside the plot area (it never hides data).

import { esc } from "./format.js";

const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf"];

/** Ticks on round numbers (1, 2 or 5 × 10ⁿ) covering [lo, hi], about `count` of them. */
export function niceTicks(lo, hi, count = 6) {
  if (!Number.isFinite(lo) || !Number.isFinite(hi)) return { lo: 0, hi: 1, ticks: [0, 1] };
  if (hi - lo < 1e-12 * Math.max(1, Math.abs(hi))) {
    const pad = Math.abs(hi) > 0 ? Math.abs(hi) * 0.05 : 1;
    lo -= pad;
    hi += pad;
  }
  const raw = (hi - lo) / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw);
  const first = Math.floor(lo / step + 1e-9) * step;
  const last = Math.ceil(hi / step - 1e-9) * step;
  const ticks = [];
  for (let t = first; t <= last + step * 1e-6; t += step) ticks.push(Math.abs(t) < step * 1e-9 ? 0 : t);
  return { lo: first, hi: last, ticks, step };
}

function tickText(t, step) {
  const decimals = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return t.toFixed(Math.min(decimals, 10));
}

function extent(values) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (Number.isFinite(v)) {
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
  }
  return [lo, hi];
}

function legend(items, x, y, width) {
  let cx = x;
  let cy = y;
  const parts = [];
  for (const it of items) {
    const w = 34 + 7 * it.name.length;
    if (cx + w > x + width && cx > x) {
      cx = x;
      cy += 18;
    }
    const dash = it.dash ? ` stroke-dasharray="${it.dash}"` : "";
    const mark = it.band
      ? `<rect x="${cx}" y="${cy - 6}" width="22" height="10" fill="${it.color}" opacity="0.2"/>`
      : `<line x1="${cx}" y1="${cy}" x2="${cx + 22}" y2="${cy}" stroke="${it.color}" stroke-width="2"${dash}/>`;
    parts.push(`${mark}<text x="${cx + 27}" y="${cy + 4}">${esc(it.name)}</text>`);
    cx += w;
  }
  return { svg: parts.join(""), height: cy - y + 18 };
}

/**
 * A line chart. `series`: [{name, x, y, color?, dash?, marks?}], `bands`: [{name, x, lo, hi}],
 * `hlines`: [{y, name}]; `xLabel`/`yLabel` carry the unit. `id` names the figure for tests and
 * for the SVG download.
 */
export function lineChart({ id, title, series, bands = [], hlines = [], xLabel, yLabel, width = 640, height = 300 }) {
  const xs = series.flatMap((s) => s.x).concat(bands.flatMap((b) => b.x));
  const ys = series.flatMap((s) => s.y).concat(bands.flatMap((b) => b.lo.concat(b.hi)), hlines.map((h) => h.y));
  const [x0, x1] = extent(xs);
  const [y0, y1] = extent(ys);
  const X = niceTicks(x0, x1, 7);
  const Y = niceTicks(y0, y1, 5);
  const left = 74;
  const right = 16;
  const top = title ? 28 : 12;
  const plotH = height;
  const plotW = width - left - right;
  const sx = (v) => left + ((v - X.lo) / (X.hi - X.lo)) * plotW;
  const sy = (v) => top + plotH - ((v - Y.lo) / (Y.hi - Y.lo)) * plotH;
  const items = series.map((s, i) => ({ name: s.name, color: s.color || COLORS[i % COLORS.length], dash: s.dash }));
  bands.forEach((b) => items.push({ name: b.name, color: b.color || "#888", band: true }));
  hlines.forEach((h) => items.push({ name: h.name, color: "#555", dash: "6 3" }));
  const leg = legend(items, left, top + plotH + 48, plotW);
  const total = top + plotH + 48 + leg.height;
  const out = [`<svg xmlns="http://www.w3.org/2000/svg" class="chart" id="${esc(id)}" data-figure="${esc(id)}" viewBox="0 0 ${width} ${total}" role="img" aria-label="${esc(title || id)}">`];
  out.push(`<style>text{font:12px system-ui,sans-serif;fill:#222}.grid{stroke:#e3e3e3}</style>`);
  if (title) out.push(`<text x="${left}" y="16" font-weight="600">${esc(title)}</text>`);
  for (const t of X.ticks) {
    out.push(`<line class="grid" x1="${sx(t)}" y1="${top}" x2="${sx(t)}" y2="${top + plotH}"/>`);
    out.push(`<text x="${sx(t)}" y="${top + plotH + 16}" text-anchor="middle">${tickText(t, X.step)}</text>`);
  }
  for (const t of Y.ticks) {
    out.push(`<line class="grid" x1="${left}" y1="${sy(t)}" x2="${left + plotW}" y2="${sy(t)}"/>`);
    out.push(`<text x="${left - 6}" y="${sy(t) + 4}" text-anchor="end">${tickText(t, Y.step)}</text>`);
  }
  out.push(`<rect x="${left}" y="${top}" width="${plotW}" height="${plotH}" fill="none" stroke="#999"/>`);
  out.push(`<text x="${left + plotW / 2}" y="${top + plotH + 34}" text-anchor="middle">${esc(xLabel)}</text>`);
  out.push(`<text transform="translate(14 ${top + plotH / 2}) rotate(-90)" text-anchor="middle">${esc(yLabel)}</text>`);
  bands.forEach((b, i) => {
    const upper = b.x.map((x, k) => `${sx(x)},${sy(b.hi[k])}`);
    const lower = b.x.map((x, k) => `${sx(x)},${sy(b.lo[k])}`).reverse();
    out.push(`<polygon points="${upper.concat(lower).join(" ")}" fill="${items[series.length + i].color}" opacity="0.2"/>`);
  });
  hlines.forEach((h) => out.push(`<line x1="${left}" x2="${left + plotW}" y1="${sy(h.y)}" y2="${sy(h.y)}" stroke="#555" stroke-dasharray="6 3"/>`));
  series.forEach((s, i) => {
    const pts = s.x.map((x, k) => (Number.isFinite(s.y[k]) ? `${sx(x).toFixed(1)},${sy(s.y[k]).toFixed(1)}` : null)).filter(Boolean);
    const dash = s.dash ? ` stroke-dasharray="${s.dash}"` : "";
    out.push(`<polyline data-series="${esc(s.name)}" points="${pts.join(" ")}" fill="none" stroke="${items[i].color}" stroke-width="1.8"${dash}/>`);
    if (s.marks) pts.forEach((p) => { const [a, b] = p.split(","); out.push(`<circle cx="${a}" cy="${b}" r="3" fill="${items[i].color}"/>`); });
  });
  out.push(leg.svg, "</svg>");
  return out.join("");
}

/**
 * Horizontal bars (`bars`: [{label, value, highlight?}]) with a vertical reference line
 * (`line`: {value, name}) — the paper's Fig. 26 ranking against the allowable.
 */
export function barChart({ id, title, bars, line, xLabel, width = 640 }) {
  const left = 170;
  const right = 20;
  const top = title ? 28 : 12;
  const row = 24;
  const plotW = width - left - right;
  const plotH = bars.length * row;
  const X = niceTicks(0, Math.max(...bars.map((b) => b.value), line ? line.value : 0) || 1, 6);
  const sx = (v) => left + ((v - X.lo) / (X.hi - X.lo)) * plotW;
  const total = top + plotH + 70;
  const out = [`<svg xmlns="http://www.w3.org/2000/svg" class="chart" id="${esc(id)}" data-figure="${esc(id)}" viewBox="0 0 ${width} ${total}" role="img" aria-label="${esc(title || id)}">`];
  out.push(`<style>text{font:12px system-ui,sans-serif;fill:#222}.grid{stroke:#e3e3e3}</style>`);
  if (title) out.push(`<text x="${left}" y="16" font-weight="600">${esc(title)}</text>`);
  for (const t of X.ticks) {
    out.push(`<line class="grid" x1="${sx(t)}" y1="${top}" x2="${sx(t)}" y2="${top + plotH}"/>`);
    out.push(`<text x="${sx(t)}" y="${top + plotH + 16}" text-anchor="middle">${tickText(t, X.step)}</text>`);
  }
  bars.forEach((b, i) => {
    const y = top + i * row;
    out.push(`<text x="${left - 6}" y="${y + row / 2 + 4}" text-anchor="end">${esc(b.label)}</text>`);
    out.push(`<rect x="${left}" y="${y + 4}" width="${Math.max(0, sx(b.value) - left)}" height="${row - 8}" fill="${b.highlight ? "#d62728" : "#1f77b4"}"/>`);
  });
  out.push(`<rect x="${left}" y="${top}" width="${plotW}" height="${plotH}" fill="none" stroke="#999"/>`);
  out.push(`<text x="${left + plotW / 2}" y="${top + plotH + 34}" text-anchor="middle">${esc(xLabel)}</text>`);
  if (line) {
    out.push(`<line x1="${sx(line.value)}" x2="${sx(line.value)}" y1="${top - 4}" y2="${top + plotH}" stroke="#555" stroke-width="1.5" stroke-dasharray="6 3"/>`);
    out.push(`<line x1="${left}" x2="${left + 22}" y1="${top + plotH + 54}" y2="${top + plotH + 54}" stroke="#555" stroke-dasharray="6 3"/><text x="${left + 27}" y="${top + plotH + 58}">${esc(line.name)}</text>`);
    out.push(`<rect x="${left + 200}" y="${top + plotH + 48}" width="22" height="10" fill="#d62728"/><text x="${left + 227}" y="${top + plotH + 58}">above the allowable</text>`);
  }
  out.push("</svg>");
  return out.join("");
}

/** A figure with its SVG download button and, under a disclosure, the values it draws. */
export function figure(svg, id, valuesTable) {
  return `<figure class="fig">${svg}<figcaption><button type="button" class="svg-download" data-svg="${esc(id)}">Download SVG</button>${
    valuesTable ? `<details><summary>Values</summary>${valuesTable}</details>` : ""
  }</figcaption></figure>`;
}

/** Wires the SVG download buttons inside `root`. */
export function wireDownloads(root) {
  root.querySelectorAll("button.svg-download").forEach((b) => {
    b.addEventListener("click", () => {
      const svg = document.getElementById(b.dataset.svg);
      if (!svg) return;
      const url = URL.createObjectURL(new Blob([svg.outerHTML], { type: "image/svg+xml" }));
      const a = document.createElement("a");
      a.href = url;
      a.download = `${b.dataset.svg}.svg`;
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 1000);
    });
  });
}
