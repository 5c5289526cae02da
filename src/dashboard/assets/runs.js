// Runs and queue: the tenant's runs by status (failed ones with their stated reasons) and the
// compute workers of this server, refreshed every 3 s.

import { api, apiText } from "./api.js";
import { esc, when, millis, duration } from "./format.js";

const STATUSES = ["queued", "running", "failed", "done", "cancelled"];

function metric(text, name) {
  const line = text.split("\n").find((l) => l.startsWith(`${name} `));
  return line ? Number(line.split(" ")[1]) : null;
}

function table(id, items, withError) {
  const rows = items
    .map((r) => {
      const ran = r.started_at ? `${duration(((r.finished_at ? millis(r.finished_at) : Date.now()) - millis(r.started_at)) / 1000)}` : "–";
      return `<tr><td class="n">${r.run_id}</td><td>${esc(r.kinematics)}</td><td class="n">${r.attempts}</td><td>${esc(when(r.created_at))}</td><td>${esc(when(r.started_at))}</td><td class="n">${ran}</td>${withError ? `<td class="status-failed">${esc(r.error || "no reason stated")}</td>` : ""}</tr>`;
    })
    .join("");
  return `<div class="scroll"><table id="${id}"><thead><tr><th class="n">run</th><th>kinematics</th><th class="n">attempts</th><th>queued at</th><th>started</th><th class="n">ran</th>${withError ? "<th>reason</th>" : ""}</tr></thead><tbody>${rows || `<tr><td colspan="${withError ? 7 : 6}">none</td></tr>`}</tbody></table></div>`;
}

async function draw(main) {
  const [counts, queued, running, failed, health, metrics] = await Promise.all([
    Promise.all(STATUSES.map((s) => api(`/v1/runs?status=${s}&limit=1`).then((v) => v.total))),
    api("/v1/runs?status=queued&limit=20"),
    api("/v1/runs?status=running&limit=50"),
    api("/v1/runs?status=failed&limit=50"),
    api("/health").catch(() => ({})),
    apiText("/metrics").catch(() => ""),
  ]);
  const busy = metric(metrics, "flexloads_worker_busy_threads");
  const cells = STATUSES.map((s, i) => `<div><b>${s}</b><span id="count-${s}">${counts[i]}</span></div>`).join("");
  main.innerHTML = `<h1>Runs and queue</h1>
  <section><div class="facts">${cells}</div></section>
  <section><h2>Workers</h2><div class="facts">
    <div><b>this server's pool</b>${esc(health.workers || "none (API only; remote workers compute)")}</div>
    <div><b>busy threads</b>${busy ?? "–"}</div>
    <div><b>runs completed / failed</b>${metric(metrics, "flexloads_worker_runs_completed_total") ?? "–"} / ${metric(metrics, "flexloads_worker_runs_failed_total") ?? "–"}</div>
    <div><b>lost leases</b>${metric(metrics, "flexloads_worker_lost_leases_total") ?? "–"}</div>
    <div><b>database</b>${esc(health.database || "–")}</div></div>
    <p class="muted">Remote <code>flexloads worker</code> processes show as running runs held by them.</p></section>
  <section><h2>Running (${running.total})</h2>${table("runs-running", running.items, false)}</section>
  <section><h2>Queued (${queued.total}, first ${queued.items.length})</h2>${table("runs-queued", queued.items, false)}</section>
  <section><h2>Failed (${failed.total})</h2>${table("runs-failed", failed.items, true)}</section>`;
}

export async function render(main) {
  await draw(main);
  const timer = setInterval(() => draw(main).catch(() => {}), 3000);
  return () => clearInterval(timer);
}
