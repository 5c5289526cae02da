// Models: the tenant's list, upload (stick-model JSON or Nastran bulk data) with the
// validation issues at their JSON paths, and one model's summary, planform and modes.

import { api } from "./api.js";
import { esc, num, pct, when, errorBox } from "./format.js";
import { planformViews } from "./planform.js";
import { wireDownloads } from "./chart.js";

const BULK = /\.(bdf|dat|nas|blk|bulk|inc)$/i;

export async function renderList(main) {
  const list = await api("/v1/models?limit=200");
  const rows = list.items
    .map((m) => `<tr><td><a href="#/models/${esc(m.id)}">${esc(m.name)}</a></td><td><code>${esc(m.id)}</code></td><td>${esc(when(m.created_at))}</td></tr>`)
    .join("");
  main.innerHTML = `<h1>Models</h1>
  <section><h2>Upload</h2>
    <form id="upload" class="fields">
      <label>Stick-model JSON, or Nastran bulk data (.bdf, .dat, .nas; several files: the first is the main deck)
        <input id="upload-file" type="file" multiple accept=".json,.bdf,.dat,.nas,.blk,.bulk,.inc,application/json,text/plain"></label>
      <label>or paste a document<textarea id="upload-text" rows="4" placeholder='{"schema": "flexloads/stick-model/1", …}'></textarea></label>
      <div><button id="upload-send" type="submit">Upload</button></div>
    </form>
    <div id="upload-result" aria-live="polite"></div>
  </section>
  <section><h2>Stored (${list.total})</h2><div class="scroll"><table id="models-table">
    <thead><tr><th>name</th><th>id</th><th>uploaded</th></tr></thead><tbody>${rows || '<tr><td colspan="3">none yet</td></tr>'}</tbody></table></div></section>`;
  main.querySelector("#upload").addEventListener("submit", (ev) => {
    ev.preventDefault();
    upload(main);
  });
}

async function uploadBody(main) {
  const files = [...main.querySelector("#upload-file").files];
  if (files.length === 0) return main.querySelector("#upload-text").value;
  if (files.length === 1 && !BULK.test(files[0].name)) return files[0].text();
  const texts = {};
  for (const f of files) texts[f.name] = await f.text();
  return { format: "nastran", files: texts, main: files[0].name, name: files[0].name.replace(BULK, "") };
}

async function upload(main) {
  const out = main.querySelector("#upload-result");
  out.innerHTML = "<p>Uploading…</p>";
  try {
    const body = await uploadBody(main);
    const m = await api("/v1/models", { method: "POST", body });
    const warnings = (m.warnings || m.summary?.warnings || []).map((w) => `<li>${esc(w.message || JSON.stringify(w))}</li>`).join("");
    out.innerHTML = `<p id="upload-ok">Stored <a href="#/models/${esc(m.id)}">${esc(m.name)}</a> (<code>${esc(m.id)}</code>).</p>${warnings ? `<ul>${warnings}</ul>` : ""}`;
  } catch (e) {
    out.innerHTML = errorBox(e);
  }
}

function facts(m) {
  const s = m.summary || {};
  const cg = s.cg || [];
  const w = s.wing || {};
  return `<div class="facts" id="model-facts">
    <div><b>mass</b><span data-value="${s.mass}">${num(s.mass, 6)} kg</span></div>
    <div><b>CG x, y, z</b>${cg.map((c) => num(c, 4)).join(", ")} m</div>
    <div><b>CG</b>${pct(s.cg_fraction_of_mac)} MAC</div>
    <div><b>wing span / area</b>${num(w.span)} m / ${num(w.area)} m²</div>
    <div><b>MAC</b>${num(w.mac)} m at x = ${num(w.mac_leading_edge_x)} m</div>
    <div><b>nodes / elements / masses</b>${s.counts ? `${s.counts.nodes} / ${s.counts.elements} / ${s.counts.lumped_masses}` : "–"}</div>
    <div><b>CLα (VLM)</b>${num(s.aerodynamics?.cl_alpha)} 1/rad</div>
    <div><b>rigid-body modes</b>${s.rigid_body_modes ?? "–"}</div>
  </div>`;
}

function modes(m) {
  const list = (m.summary?.modes || []).filter((x) => x.description?.deformation !== "rigid_body").slice(0, 10);
  const rows = list
    .map((x) => `<tr><td class="n">${x.index}</td><td class="n">${num(x.frequency_hz, 4)}</td><td>${esc(x.description?.text)}</td></tr>`)
    .join("");
  return `<table id="modes"><thead><tr><th class="n">mode</th><th class="n">f [Hz]</th><th>shape</th></tr></thead><tbody>${rows}</tbody></table>
  <p class="muted">The first ten elastic modes of the free aircraft (rigid-body modes left out); shapes are described by their dominant component and symmetry.</p>`;
}

export async function renderOne(main, id) {
  const [m, doc] = await Promise.all([api(`/v1/models/${id}`), api(`/v1/models/${id}/document`)]);
  const warnings = (m.summary?.warnings || []).map((w) => `<li>${esc(w.message || JSON.stringify(w))}</li>`).join("");
  main.innerHTML = `<h1>${esc(m.name)}</h1><p class="muted"><code>${esc(m.id)}</code> · uploaded ${esc(when(m.created_at))} · <a href="#/analyses?model=${esc(m.id)}">analyse</a> · <a href="#/studies">study</a></p>
  <section><h2>Summary</h2>${facts(m)}${warnings ? `<h2>Warnings</h2><ul>${warnings}</ul>` : ""}</section>
  <section><h2>Planform</h2>${planformViews(doc, m.summary)}</section>
  <section><h2>Modes</h2>${modes(m)}</section>`;
  wireDownloads(main);
}
