// A completed study's figures: the ranking against the allowable (the paper's Fig. 26), per
// parameter the peaks against the parameter (Figs. 5–19) and Δ with its local-linear
// prediction Δ̂ and the allowable band Δ̂ ± ε·|M_NL,0| (Figs. 20–25).

import { esc, num } from "./format.js";
import { lineChart, barChart, figure } from "./chart.js";

export function rankingFigure(sens) {
  const bars = sens.ranking.map((r) => ({ label: r.parameter, value: r.max_error * 100, highlight: r.max_error > sens.allowable_error }));
  const svg = barChart({ id: "fig-ranking", title: "Largest local-linear prediction error by parameter", bars, line: { value: sens.allowable_error * 100, name: `allowable ${num(sens.allowable_error * 100)} %` }, xLabel: "largest error of Δ̂ [% of the baseline peak]" });
  return figure(svg, "fig-ranking");
}

function valuesTable(id, p, side) {
  const s = p[side];
  const rows = (p.values || [])
    .map((x, k) => `<tr><td class="n" data-value="${x}">${num(x)}</td><td class="n" data-value="${s.linear[k]}">${num(s.linear[k] / 1000, 6)}</td><td class="n" data-value="${s.nonlinear[k]}">${num(s.nonlinear[k] / 1000, 6)}</td><td class="n" data-value="${s.increment[k]}">${num(s.increment[k] / 1000, 5)}</td><td class="n" data-value="${s.check?.prediction?.[k]}">${num((s.check?.prediction?.[k] ?? NaN) / 1000, 5)}</td></tr>`)
    .join("");
  return `<table id="${id}"><thead><tr><th class="n">${esc(p.parameter)} [${esc(p.unit)}]</th><th class="n">M_L [kN·m]</th><th class="n">M_NL [kN·m]</th><th class="n">Δ [kN·m]</th><th class="n">Δ̂ [kN·m]</th></tr></thead><tbody>${rows}</tbody></table>`;
}

function oneParameter(p, i, allowable) {
  const x = p.values || [];
  const name = p.label || p.parameter;
  const xLabel = `${name} [${p.unit}]`;
  const parts = [];
  for (const side of ["positive", "negative"]) {
    const s = p[side];
    if (!s) continue;
    const sign = side === "positive" ? "positive" : "negative";
    const peaks = lineChart({
      id: `fig-peaks-${i}-${side}`,
      title: `${name}: ${sign} peak of the root bending moment`,
      series: [
        { name: "linear M_L", x, y: s.linear.map((v) => v / 1000), dash: "5 3", marks: true },
        { name: "nonlinear M_NL", x, y: s.nonlinear.map((v) => v / 1000), marks: true },
      ],
      xLabel,
      yLabel: "peak [kN·m]",
      height: 200,
    });
    const band = s.check?.prediction ? s.check.prediction.map((v) => allowable * s.normaliser) : null;
    const delta = lineChart({
      id: `fig-delta-${i}-${side}`,
      title: `${name}: ${sign} Δ = M_NL − M_L and its local-linear prediction`,
      series: [
        { name: "Δ computed", x, y: s.increment.map((v) => v / 1000), marks: true, color: "#9467bd" },
        ...(band ? [{ name: "Δ̂ local linear", x, y: s.check.prediction.map((v) => v / 1000), dash: "5 3", color: "#555" }] : []),
      ],
      bands: band ? [{ name: `allowable ±${num(allowable * 100)} %`, x, lo: s.check.prediction.map((v, k) => (v - band[k]) / 1000), hi: s.check.prediction.map((v, k) => (v + band[k]) / 1000), color: "#2ca02c" }] : [],
      xLabel,
      yLabel: "Δ [kN·m]",
      height: 200,
    });
    parts.push(`<div>${figure(peaks, `fig-peaks-${i}-${side}`, valuesTable(`values-${i}-${side}`, p, side))}${figure(delta, `fig-delta-${i}-${side}`)}</div>`);
  }
  return `<h2 id="parameter-${i}">${esc(name)} <span class="${p.verdict === "local sensitivity adequate" ? "verdict-ok" : "verdict-bad"}">${esc(p.verdict)}</span></h2><div class="grid2">${parts.join("")}</div>`;
}

export function parameterFigures(results) {
  const params = results.parameters || [];
  return params.map((p, i) => oneParameter(p, i, results.allowable_error)).join("");
}
