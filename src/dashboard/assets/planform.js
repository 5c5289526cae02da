// The model drawn from above (x–y) and from the front (y–z): beam nodes and elements, lumped
// masses (area ∝ mass), lifting surfaces from their stations' leading edges and chords, the CG.

import { esc } from "./format.js";
import { niceTicks, figure } from "./chart.js";

const LENGTH = { si: "m", "in-lbf-s": "in", "ft-lbf-s": "ft", "mm-N-s": "mm" };
const COLORS = { fuselage: "#555", wing: "#1f77b4", horizontal_tail: "#2ca02c", vertical_tail: "#9467bd", engine: "#d62728" };

function collect(doc) {
  const nodes = new Map();
  const comps = [];
  for (const c of doc.components || []) {
    const own = new Map((c.nodes || []).map((n) => [n.id, n.position]));
    own.forEach((p, k) => nodes.set(`${c.name}/${k}`, p));
    comps.push({
      kind: c.kind,
      nodes: [...own.values()],
      elements: (c.elements || []).map((e) => e.nodes.map((n) => own.get(n))).filter((e) => e[0] && e[1]),
      masses: (c.masses || []).map((m) => ({ at: own.get(m.node), mass: m.mass })).filter((m) => m.at),
      surfaces: (c.lifting_surfaces || []).map((s) => s.stations || []),
    });
  }
  return comps;
}

/** One view: `u`, `v` pick the coordinates drawn right and up (0 = x, 1 = y, 2 = z). */
function view({ id, title, comps, u, v, flipU, unit, cg, uLabel, vLabel }) {
  const pu = (p) => (flipU ? -p[u] : p[u]);
  const pts = [];
  comps.forEach((c) => {
    c.nodes.forEach((p) => pts.push(p));
    c.surfaces.forEach((st) => st.forEach((s) => { pts.push(s.leading_edge); pts.push([s.leading_edge[0] + s.chord, s.leading_edge[1], s.leading_edge[2]]); }));
  });
  if (pts.length === 0) return "<p>No nodes.</p>";
  const U = niceTicks(Math.min(...pts.map(pu)), Math.max(...pts.map(pu)), 8);
  const V = niceTicks(Math.min(...pts.map((p) => p[v])), Math.max(...pts.map((p) => p[v])), 8);
  const width = 620;
  const left = 56;
  const top = 24;
  const scale = (width - left - 16) / (U.hi - U.lo);
  const height = Math.max(60, (V.hi - V.lo) * scale);
  const sx = (p) => left + (pu(p) - U.lo) * scale;
  const sy = (p) => top + height - (p[v] - V.lo) * scale;
  const o = [`<svg xmlns="http://www.w3.org/2000/svg" class="chart" id="${id}" data-figure="${id}" viewBox="0 0 ${width} ${top + height + 44}" role="img" aria-label="${esc(title)}">`,
    `<style>text{font:12px system-ui,sans-serif;fill:#222}.grid{stroke:#eee}</style><text x="${left}" y="14" font-weight="600">${esc(title)}</text>`];
  U.ticks.forEach((t) => { const x = left + (t - U.lo) * scale; o.push(`<line class="grid" x1="${x}" x2="${x}" y1="${top}" y2="${top + height}"/><text x="${x}" y="${top + height + 15}" text-anchor="middle">${flipU ? -t || 0 : t}</text>`); });
  V.ticks.forEach((t) => { const y = top + height - (t - V.lo) * scale; o.push(`<line class="grid" x1="${left}" x2="${width - 16}" y1="${y}" y2="${y}"/><text x="${left - 5}" y="${y + 4}" text-anchor="end">${t}</text>`); });
  o.push(`<text x="${(left + width) / 2}" y="${top + height + 34}" text-anchor="middle">${uLabel} [${unit}]</text>`);
  o.push(`<text transform="translate(12 ${top + height / 2}) rotate(-90)" text-anchor="middle">${vLabel} [${unit}]</text>`);
  const maxMass = Math.max(1e-12, ...comps.flatMap((c) => c.masses.map((m) => m.mass)));
  comps.forEach((c) => {
    const col = COLORS[c.kind] || "#444";
    c.surfaces.forEach((st) => {
      const le = st.map((s) => s.leading_edge);
      const te = st.map((s) => [s.leading_edge[0] + s.chord, s.leading_edge[1], s.leading_edge[2]]).reverse();
      o.push(`<polygon points="${le.concat(te).map((p) => `${sx(p).toFixed(1)},${sy(p).toFixed(1)}`).join(" ")}" fill="${col}" fill-opacity="0.12" stroke="${col}" stroke-width="0.8"/>`);
    });
    c.elements.forEach(([a, b]) => o.push(`<line x1="${sx(a).toFixed(1)}" y1="${sy(a).toFixed(1)}" x2="${sx(b).toFixed(1)}" y2="${sy(b).toFixed(1)}" stroke="${col}" stroke-width="1.6"/>`));
    c.nodes.forEach((p) => o.push(`<circle cx="${sx(p).toFixed(1)}" cy="${sy(p).toFixed(1)}" r="1.6" fill="${col}"/>`));
    c.masses.forEach((m) => o.push(`<circle cx="${sx(m.at).toFixed(1)}" cy="${sy(m.at).toFixed(1)}" r="${(2 + 8 * Math.sqrt(m.mass / maxMass)).toFixed(1)}" fill="none" stroke="#e07b00" stroke-width="1"/>`));
  });
  if (cg) o.push(`<g stroke="#000" stroke-width="1.5"><line x1="${sx(cg) - 6}" x2="${sx(cg) + 6}" y1="${sy(cg)}" y2="${sy(cg)}"/><line x1="${sx(cg)}" x2="${sx(cg)}" y1="${sy(cg) - 6}" y2="${sy(cg) + 6}"/></g>`);
  o.push("</svg>");
  return figure(o.join(""), id);
}

export function planformViews(doc, summary) {
  const comps = collect(doc);
  const unit = LENGTH[doc.units || "si"] || "model length unit";
  const cg = doc.units && doc.units !== "si" ? null : summary?.cg;
  const legend = `<p class="muted">Lines: beams on their elastic axes; dots: nodes; orange circles: lumped masses (area ∝ mass); shaded: lifting surfaces; cross: CG. Colours by component kind: ${Object.entries(COLORS).map(([k, c]) => `<span style="color:${c}">${k.replace("_", " ")}</span>`).join(", ")}.</p>`;
  return `<div class="grid2">${view({ id: "planform-top", title: "From above", comps, u: 0, v: 1, unit, cg, uLabel: "x", vLabel: "y" })}${view({ id: "planform-front", title: "From the front", comps, u: 1, v: 2, flipU: true, unit, cg, uLabel: "y (seen from ahead: +y on the left)", vLabel: "z" })}</div>${legend}`;
}
