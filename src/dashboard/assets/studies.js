// Studies: the list, a new study from a preset of the paper's Table 1 (editable as JSON), and
// one study: live progress from its event stream with counts and ETA; once completed the
// ranking, the figures per parameter, the verdict table and the downloads.

import { api, streamEvents } from "./api.js";
import { esc, num, pct, when, millis, duration, download, errorBox } from "./format.js";
import { rankingFigure, parameterFigures } from "./study_figures.js";
import { wireDownloads } from "./chart.js";

const PAPER_GUSTS = [
  { u_ds: 24.05, gradient: 15.24, direction: "vertical", sign: "up", front_x: -10.0 },
  { u_ds: 24.05, gradient: 15.24, direction: "vertical", sign: "down", front_x: -10.0 },
];
const PAPER_OPTIONS = { step: 0.0025, duration: 1.5714285714285714, spectral_radius: 0.9, damping_ratio: 0.02, vlm_correction: true };
const TABLE_1 = [
  { parameter: "wing_stiffness", baseline: 1.0, lower: 0.25, upper: 1.0, step: 0.075, scheme: "backward" },
  { parameter: "wing_position", baseline: 0.0, lower: -0.127, upper: 0.127, step: 0.0254, scheme: "central" },
  { parameter: "tail_position", baseline: 0.0, lower: -0.254, upper: 0.254, step: 0.0508, scheme: "central" },
  { parameter: "engine_position_x", baseline: 0.0, lower: -0.127, upper: 0.127, step: 0.0254, scheme: "central" },
  { parameter: "engine_position_y", baseline: 0.0, lower: -0.127, upper: 0.127, step: 0.0254, scheme: "central" },
  { parameter: "engine_mass", baseline: 0.0, lower: -0.05, upper: 0.05, step: 0.01, scheme: "central" },
];

/** Study definitions to start from: the paper's study and parts of it. */
export const PRESETS = {
  paper: { label: "Paper study: Table 1, both gusts (244 runs)", parameters: TABLE_1, gusts: PAPER_GUSTS, options: PAPER_OPTIONS },
  stiffness: { label: "Wing stiffness Î₁₁ 0.25 … 1, both gusts", parameters: [TABLE_1[0]], gusts: PAPER_GUSTS, options: PAPER_OPTIONS },
  engine_small: {
    label: "Engine mass ±1 %, gust up, coarse (quick look)",
    parameters: [{ parameter: "engine_mass", baseline: 0.0, lower: -0.01, upper: 0.01, step: 0.01, scheme: "central" }],
    gusts: [PAPER_GUSTS[0]],
    options: { step: 0.005, duration: 0.6, spectral_radius: 0.9, damping_ratio: 0.02, vlm_correction: true },
  },
};

export function definition(preset, model) {
  const p = PRESETS[preset];
  return { schema: "flexloads/study/1", model, parameters: p.parameters, flight: { density: 1.225, airspeed: 140.0, load_factor: 1.0 }, gusts: p.gusts, allowable_error: 0.008, options: p.options };
}

function progressText(p) {
  return `${p.done} done · ${p.running} running · ${p.queued} queued · ${p.failed} failed · ${p.cancelled} cancelled of ${p.total}`;
}

export async function renderList(main) {
  const [models, list] = await Promise.all([api("/v1/models?limit=200"), api("/v1/studies?limit=100")]);
  const options = models.items.map((m) => `<option value="${esc(m.id)}">${esc(m.name)} (${esc(m.id)})</option>`).join("");
  const presets = Object.entries(PRESETS).map(([k, p]) => `<option value="${k}">${esc(p.label)}</option>`).join("");
  const rows = list.items
    .map((s) => `<tr><td><a href="#/studies/${esc(s.id)}">${esc(s.id)}</a></td><td>${esc(s.name)}</td><td class="status-${esc(s.status)}">${esc(s.status)}</td><td>${esc(s.parameters.join(", "))}</td><td class="n">${s.progress.done}/${s.progress.total}</td><td>${esc(when(s.created_at))}</td></tr>`)
    .join("");
  main.innerHTML = `<h1>Studies</h1>
  <section><h2>New study</h2><form id="study-form" class="fields">
    <label>model<select id="study-model">${options}</select></label>
    <label>preset<select id="study-preset">${presets}</select></label>
    <label style="grid-column: 1 / -1">definition (flexloads/study/1; edit freely)<textarea id="study-json" spellcheck="false"></textarea></label>
    <div><button type="submit" id="study-submit">Submit study</button></div></form><div id="study-result" aria-live="polite"></div></section>
  <section><h2>Stored (${list.total})</h2><div class="scroll"><table id="studies-table"><thead><tr><th>id</th><th>model</th><th>status</th><th>parameters</th><th class="n">runs done</th><th>submitted</th></tr></thead><tbody>${rows || '<tr><td colspan="6">none yet</td></tr>'}</tbody></table></div></section>`;
  const fill = () => {
    main.querySelector("#study-json").value = JSON.stringify(definition(main.querySelector("#study-preset").value, main.querySelector("#study-model").value), null, 2);
  };
  main.querySelector("#study-model").addEventListener("change", fill);
  main.querySelector("#study-preset").addEventListener("change", fill);
  fill();
  main.querySelector("#study-form").addEventListener("submit", async (ev) => {
    ev.preventDefault();
    try {
      const s = await api("/v1/studies", { method: "POST", body: main.querySelector("#study-json").value });
      location.hash = `#/studies/${s.id}`;
    } catch (e) {
      main.querySelector("#study-result").innerHTML = errorBox(e);
    }
  });
}

function showProgress(main, s) {
  const p = s.progress;
  const finished = p.done + p.failed + p.cancelled;
  const elapsed = (Date.now() - millis(s.created_at)) / 1000;
  const eta = s.status === "running" && p.done > 0 ? duration((elapsed * (p.total - finished)) / p.done) : "–";
  main.querySelector("#study-status").textContent = s.status;
  main.querySelector("#study-status").className = `status-${s.status}`;
  main.querySelector("#study-progress").max = p.total;
  main.querySelector("#study-progress").value = finished;
  main.querySelector("#study-counts").textContent = progressText(p);
  main.querySelector("#study-counts").dataset.done = p.done;
  main.querySelector("#study-counts").dataset.total = p.total;
  main.querySelector("#study-eta").textContent = s.status === "running" ? `ETA ${eta}` : s.finished_at ? `finished ${when(s.finished_at)}` : "";
  main.querySelector("#study-cancel").hidden = s.status !== "running";
}

function verdictTable(sens) {
  const rows = sens.ranking
    .map((r) => {
      const p = sens.parameters[r.index] || {};
      const bad = r.verdict !== "local sensitivity adequate";
      return `<tr data-parameter="${esc(r.parameter)}"><td class="n">${r.rank}</td><td>${esc(p.label || r.parameter)}</td><td>${esc(r.unit)}</td><td class="n" data-value="${r.max_error}">${pct(r.max_error)}</td><td class="n" data-value="${r.peak_change}">${pct(r.peak_change)}</td><td class="n">${num(p.positive?.zeta?.value / 1000)}</td><td class="n">${num(p.negative?.zeta?.value / 1000)}</td><td>${esc((p.adequate_range || []).map((x) => num(x)).join(" … "))}</td><td class="${bad ? "verdict-bad" : "verdict-ok"}">${esc(r.verdict)}</td></tr>`;
    })
    .join("");
  return `<div class="scroll"><table id="verdicts"><thead><tr><th class="n">rank</th><th>parameter</th><th>unit</th><th class="n">largest error</th><th class="n">peak change</th><th class="n">ζ⁺ [kN·m/unit]</th><th class="n">ζ⁻ [kN·m/unit]</th><th>adequate range</th><th>verdict</th></tr></thead><tbody>${rows}</tbody></table></div>
  <p class="muted">Error: |Δ − Δ̂| over the baseline nonlinear peak of the same sign; allowable ${pct(sens.allowable_error)}. Monitored: ${esc(sens.monitor?.quantity || "bending_moment")} at ${esc(sens.station)}.</p>`;
}

/** One row per parameter value and peak sign: the numbers every figure draws. */
export function resultsCsv(results) {
  const lines = ["parameter,unit,value,side,linear_N_m,nonlinear_N_m,increment_N_m,prediction_N_m,error"];
  for (const p of results.parameters || []) {
    for (const side of ["positive", "negative"]) {
      const s = p[side];
      (p.values || []).forEach((x, k) => {
        lines.push([p.label || p.parameter, p.unit, x, side, s.linear[k], s.nonlinear[k], s.increment[k], s.check?.prediction?.[k] ?? "", s.check?.error?.[k] ?? ""].join(","));
      });
    }
  }
  return `${lines.join("\n")}\n`;
}

async function showResults(main, id) {
  const [sens, res] = await Promise.all([api(`/v1/studies/${id}/sensitivities`), api(`/v1/studies/${id}/results`)]);
  const results = res.results;
  const box = main.querySelector("#study-results");
  box.innerHTML = `<section><h2>Ranking</h2>${rankingFigure(sens)}${verdictTable(sens)}
    <p><button type="button" id="dl-json">Download results (JSON)</button> <button type="button" id="dl-csv">Download results (CSV)</button></p></section>
    <section><h2>Per parameter</h2>${parameterFigures(results)}</section>`;
  box.querySelector("#dl-json").addEventListener("click", () => download(`${id}-results.json`, "application/json", JSON.stringify(res, null, 2)));
  box.querySelector("#dl-csv").addEventListener("click", () => download(`${id}-results.csv`, "text/csv", resultsCsv(results)));
  wireDownloads(box);
}

export async function renderOne(main, id) {
  const s = await api(`/v1/studies/${id}`);
  main.innerHTML = `<h1>Study <code>${esc(s.id)}</code></h1>
  <p class="muted">${esc(s.name)} · model <a href="#/models/${esc(s.model_id)}"><code>${esc(s.model_id)}</code></a> · parameters ${esc(s.parameters.join(", "))} · submitted ${esc(when(s.created_at))} · ${s.shared_runs} runs shared with earlier work</p>
  <section><p>Status: <strong id="study-status"></strong> <span id="study-eta" class="muted"></span></p>
  <progress id="study-progress" value="0" max="1"></progress><p id="study-counts" role="status" aria-live="polite"></p>
  <button type="button" id="study-cancel" hidden>Cancel study</button></section>
  <div id="study-results"></div>`;
  showProgress(main, s);
  main.querySelector("#study-cancel").addEventListener("click", async () => {
    try {
      showProgress(main, await api(`/v1/studies/${id}/cancel`, { method: "POST" }));
    } catch (e) {
      main.querySelector("#study-results").innerHTML = errorBox(e);
    }
  });
  const stop = new AbortController();
  const settle = async (latest) => {
    showProgress(main, latest);
    if (latest.status === "completed") await showResults(main, id);
    main.dataset.settled = "true";
  };
  if (s.status === "running") {
    main.dataset.settled = "false";
    let last = s;
    streamEvents(`/v1/studies/${id}/events`, (name, data) => {
      if (data && data.progress) {
        last = data;
        showProgress(main, data);
      }
    }, stop.signal)
      .then(async () => settle(await api(`/v1/studies/${id}`).catch(() => last)))
      .catch((e) => {
        if (e.name !== "AbortError") main.querySelector("#study-results").innerHTML = errorBox(e);
      });
  } else {
    await settle(s);
  }
  return () => stop.abort();
}
