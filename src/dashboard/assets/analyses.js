// Analyses: the form with the paper gust's defaults (docs/reference-aircraft.md: U_ds 24.05 m/s,
// H 15.24 m, 140 m/s at sea level) and one analysis: wing-root bending linear against
// nonlinear (the paper's Fig. 4) with Δ(t) below it, every station's peaks, tips, trim and
// diagnostics, and the rigid-body states.

import { api } from "./api.js";
import { esc, num, kNm, when, errorBox } from "./format.js";
import { lineChart, figure, wireDownloads } from "./chart.js";

const FIELDS = [
  ["flight.density", "density [kg/m³]", 1.225],
  ["flight.airspeed", "airspeed [m/s]", 140.0],
  ["flight.load_factor", "load factor [-]", 1.0],
  ["gust.u_ds", "gust design velocity U_ds [m/s]", 24.05],
  ["gust.gradient", "gust gradient H [m]", 15.24],
  ["gust.front_x", "gust front at t = 0, x [m]", -10.0],
  ["options.step", "time step [s]", 0.0025],
  ["options.duration", "duration [s]", 1.5714],
  ["options.spectral_radius", "spectral radius ρ∞ [-]", 0.9],
  ["options.damping_ratio", "structural damping ratio [-]", 0.02],
];

function set(obj, path, v) {
  const [a, b] = path.split(".");
  obj[a] = obj[a] || {};
  obj[a][b] = v;
}

export async function renderList(main) {
  const query = new URLSearchParams(location.hash.split("?")[1] || "");
  const [models, list] = await Promise.all([api("/v1/models?limit=200"), api("/v1/analyses?limit=50")]);
  const options = models.items.map((m) => `<option value="${esc(m.id)}"${m.id === query.get("model") ? " selected" : ""}>${esc(m.name)} (${esc(m.id)})</option>`).join("");
  const inputs = FIELDS.map(([p, label, v]) => `<label>${label}<input name="${p}" type="number" step="any" value="${v}" required></label>`).join("");
  const rows = list.items
    .map((a) => `<tr><td><a href="#/analyses/${esc(a.id)}">${esc(a.id)}</a></td><td class="status-${esc(a.status)}">${esc(a.status)}</td><td><code>${esc(a.model_id)}</code></td><td>${esc(when(a.created_at))}</td></tr>`)
    .join("");
  main.innerHTML = `<h1>Analyses</h1>
  <section><h2>New analysis</h2><form id="analysis-form" class="fields">
    <label>model<select name="model" required>${options}</select></label>
    ${inputs}
    <label>gust direction<select name="gust.direction"><option>vertical</option><option>lateral</option></select></label>
    <label>gust sign<select name="gust.sign"><option>up</option><option>down</option></select></label>
    <label>kinematics<select name="kinematics"><option>both</option><option>linear</option><option>nonlinear</option></select></label>
    <label>VLM correction<select name="options.vlm_correction"><option value="true">on</option><option value="false">off</option></select></label>
    <div><button type="submit">Submit</button></div></form><div id="analysis-result" aria-live="polite"></div></section>
  <section><h2>Recent (${list.total})</h2><div class="scroll"><table><thead><tr><th>id</th><th>status</th><th>model</th><th>submitted</th></tr></thead><tbody>${rows || '<tr><td colspan="4">none yet</td></tr>'}</tbody></table></div></section>`;
  main.querySelector("#analysis-form").addEventListener("submit", async (ev) => {
    ev.preventDefault();
    const f = new FormData(ev.target);
    const body = { schema: "flexloads/analysis/1", model: f.get("model"), kinematics: f.get("kinematics") };
    FIELDS.forEach(([p]) => set(body, p, Number(f.get(p))));
    set(body, "gust.direction", f.get("gust.direction"));
    set(body, "gust.sign", f.get("gust.sign"));
    set(body, "options.vlm_correction", f.get("options.vlm_correction") === "true");
    try {
      const a = await api("/v1/analyses", { method: "POST", body });
      location.hash = `#/analyses/${a.id}`;
    } catch (e) {
      main.querySelector("#analysis-result").innerHTML = errorBox(e);
    }
  });
}

function peaksTable(runs) {
  const rows = [];
  for (const r of runs) {
    for (const s of r.result?.stations || []) {
      rows.push(`<tr><td>${esc(s.station)}</td><td>${esc(r.kinematics)}</td><td class="n">${kNm(s.one_g)}</td><td class="n">${kNm(s.max)}</td><td class="n">${num(s.max_time)}</td><td class="n">${kNm(s.min)}</td><td class="n">${num(s.min_time)}</td></tr>`);
    }
  }
  return `<div class="scroll"><table id="station-peaks"><thead><tr><th>station</th><th>kinematics</th><th class="n">1 g [kN·m]</th><th class="n">max [kN·m]</th><th class="n">at [s]</th><th class="n">min [kN·m]</th><th class="n">at [s]</th></tr></thead><tbody>${rows.join("")}</tbody></table></div>`;
}

function tipsTable(runs) {
  const rows = runs.flatMap((r) => (r.result?.tips || []).map((t) => `<tr><td>${esc(t.tip)}</td><td>${esc(r.kinematics)}</td><td class="n">${num(t.one_g)}</td><td class="n">${num(t.max)}</td><td class="n">${num(t.max_time)}</td><td class="n">${num(t.min)}</td><td class="n">${num(t.min_time)}</td></tr>`));
  return `<table id="tips"><thead><tr><th>tip</th><th>kinematics</th><th class="n">1 g [m]</th><th class="n">max [m]</th><th class="n">at [s]</th><th class="n">min [m]</th><th class="n">at [s]</th></tr></thead><tbody>${rows.join("")}</tbody></table>`;
}

function diagnostics(runs) {
  const rows = runs.map((r) => {
    const d = r.result?.diagnostics || {};
    const t = r.result?.trim || {};
    return `<tr><td>${esc(r.kinematics)}</td><td class="status-${esc(r.status)}">${esc(r.status)}${r.error ? `: ${esc(r.error)}` : ""}</td><td class="n">${num(t.angle_of_attack_deg)}</td><td class="n">${esc((t.controls_deg || []).map((c) => `${c[0]} ${num(c[1])}`).join(", "))}</td><td class="n">${d.steps ?? "–"}</td><td class="n">${d.newton_iterations ?? "–"}</td><td class="n">${num(d.worst_residual)}</td><td class="n">${num(d.wall_time_s)}</td></tr>`;
  });
  return `<div class="scroll"><table id="diagnostics"><thead><tr><th>run</th><th>status</th><th class="n">trim α [°]</th><th class="n">trim controls [°]</th><th class="n">steps</th><th class="n">Newton iterations</th><th class="n">worst residual</th><th class="n">wall time [s]</th></tr></thead><tbody>${rows.join("")}</tbody></table></div>`;
}

async function bendingFigures(main, id, station) {
  const h = await api(`/v1/analyses/${id}/histories?station=${encodeURIComponent(station)}`);
  const lin = h.runs.find((r) => r.kinematics === "linear");
  const non = h.runs.find((r) => r.kinematics === "nonlinear");
  const series = h.runs.map((r) => ({ name: r.kinematics, x: r.time, y: r.bending_moment.map((v) => v / 1000), dash: r.kinematics === "linear" ? "5 3" : "" }));
  let html = figure(lineChart({ id: "fig-bending", title: `Bending moment at ${station}`, series, xLabel: "time t [s]", yLabel: "bending moment [kN·m]" }), "fig-bending");
  if (lin && non && lin.time.length === non.time.length) {
    const delta = non.bending_moment.map((v, k) => (v - lin.bending_moment[k]) / 1000);
    html += figure(lineChart({ id: "fig-delta", title: "Nonlinear increment Δ(t) = M_NL − M_L", series: [{ name: "Δ", x: lin.time, y: delta, color: "#9467bd" }], xLabel: "time t [s]", yLabel: "Δ [kN·m]", height: 200 }), "fig-delta");
  }
  main.querySelector("#bending").innerHTML = html;
  wireDownloads(main.querySelector("#bending"));
}

async function rigidBody(main, runs) {
  const parts = [];
  for (const r of runs.filter((x) => x.status === "done")) {
    const h = await api(`/v1/runs/${r.run_id}/histories?station=rigid_body`);
    parts.push({ name: `plunge, ${r.kinematics}`, x: h.time, y: h.plunge, dash: r.kinematics === "linear" ? "5 3" : "" });
    parts.push({ name: `pitch ×10, ${r.kinematics}`, x: h.time, y: h.pitch.map((p) => p * 10), dash: r.kinematics === "linear" ? "5 3" : "" });
  }
  if (parts.length) main.querySelector("#rigid").innerHTML = figure(lineChart({ id: "fig-rigid", title: "Rigid-body states", series: parts, xLabel: "time t [s]", yLabel: "plunge [m], pitch ×10 [rad]", height: 200 }), "fig-rigid");
  wireDownloads(main.querySelector("#rigid"));
}

export async function renderOne(main, id) {
  let a = await api(`/v1/analyses/${id}`);
  let timer = null;
  const draw = async () => {
    const runs = a.runs || [];
    const busy = a.status === "queued" || a.status === "running";
    const stations = [...new Set(runs.flatMap((r) => (r.result?.stations || []).map((s) => s.station)))];
    const inc = (a.nonlinear_increment || []).map((d) => `<tr><td>${esc(d.station)}</td><td class="n">${kNm(d.one_g)}</td><td class="n">${kNm(d.max)}</td><td class="n">${kNm(d.min)}</td></tr>`).join("");
    main.innerHTML = `<h1>Analysis <code>${esc(a.id)}</code></h1>
    <p>Status: <strong id="analysis-status" class="status-${esc(a.status)}">${esc(a.status)}</strong> · model <a href="#/models/${esc(a.model_id)}"><code>${esc(a.model_id)}</code></a> · submitted ${esc(when(a.created_at))}${busy ? " · refreshing every 2 s" : ""}</p>
    ${stations.length && !busy ? `<section><label>station <select id="station">${stations.map((s) => `<option${s === "wing_root_right" ? " selected" : ""}>${esc(s)}</option>`).join("")}</select></label><div id="bending"></div></section>` : ""}
    ${inc ? `<section><h2>Nonlinear increment of the peaks (nonlinear − linear)</h2><div class="scroll"><table id="increments"><thead><tr><th>station</th><th class="n">Δ 1 g [kN·m]</th><th class="n">Δ max [kN·m]</th><th class="n">Δ min [kN·m]</th></tr></thead><tbody>${inc}</tbody></table></div></section>` : ""}
    <section><h2>Station peaks (bending moment)</h2>${peaksTable(runs)}</section>
    <section><h2>Tip deflection</h2>${tipsTable(runs)}</section>
    <section><h2>Rigid-body states</h2><div id="rigid"></div></section>
    <section><h2>Trim and diagnostics</h2>${diagnostics(runs)}</section>`;
    // Histories are served once both runs are done (a running run's answer is 409).
    if (stations.length && !busy) {
      const sel = main.querySelector("#station");
      sel.addEventListener("change", () => bendingFigures(main, id, sel.value));
      await bendingFigures(main, id, sel.value);
      await rigidBody(main, runs);
    }
    if (busy) {
      timer = setTimeout(async () => {
        a = await api(`/v1/analyses/${id}`);
        draw().catch((e) => (main.innerHTML = errorBox(e)));
      }, 2000);
    }
  };
  await draw();
  return () => clearTimeout(timer);
}
