// The ranking aggregated over the tenant's completed studies: per parameter how many studies,
// how often a nonlinear re-analysis was required, the largest and the mean prediction error.

import { api } from "./api.js";
import { esc, pct } from "./format.js";
import { barChart, figure, wireDownloads } from "./chart.js";

export async function render(main) {
  const agg = await api("/v1/aggregates/ranking");
  const rows = agg.items
    .map((r) => `<tr data-parameter="${esc(r.parameter)}"><td class="n">${r.rank}</td><td>${esc(r.parameter)}</td><td class="n">${r.studies}</td><td class="n">${r.reanalysis_required}</td><td class="n" data-value="${r.max_error}">${pct(r.max_error)}</td><td class="n" data-value="${r.mean_max_error}">${pct(r.mean_max_error)}</td></tr>`)
    .join("");
  const fig = agg.items.length
    ? figure(barChart({ id: "fig-cross-ranking", title: "Largest prediction error over all completed studies", bars: agg.items.map((r) => ({ label: r.parameter, value: r.max_error * 100, highlight: r.reanalysis_required > 0 })), xLabel: "largest error of Δ̂ [% of the baseline peak]" }), "fig-cross-ranking")
    : "";
  main.innerHTML = `<h1>Ranking over ${agg.studies} completed ${agg.studies === 1 ? "study" : "studies"}</h1>
  <section>${fig}<div class="scroll"><table id="cross-ranking"><thead><tr><th class="n">rank</th><th>parameter</th><th class="n">studies</th><th class="n">re-analysis required</th><th class="n">largest error</th><th class="n">mean of largest errors</th></tr></thead><tbody>${rows || '<tr><td colspan="6">no completed study yet</td></tr>'}</tbody></table></div>
  <p class="muted">Red bars: a nonlinear re-analysis was required in at least one study.</p></section>`;
  wireDownloads(main);
}
