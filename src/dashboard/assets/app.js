// The dashboard's hash router and key form. Each page module exports `render(main, params)`
// and may return a function that stops its timers and streams when the page is left.

import { ApiError, apiKey, setApiKey } from "./api.js";
import { errorBox } from "./format.js";
import * as models from "./models.js";
import * as analyses from "./analyses.js";
import * as studies from "./studies.js";
import * as runs from "./runs.js";
import * as ranking from "./ranking.js";

const ROUTES = [
  [/^#\/models$/, models.renderList],
  [/^#\/models\/([\w-]+)$/, models.renderOne],
  [/^#\/analyses$/, analyses.renderList],
  [/^#\/analyses\/([\w-]+)$/, analyses.renderOne],
  [/^#\/studies$/, studies.renderList],
  [/^#\/studies\/([\w-]+)$/, studies.renderOne],
  [/^#\/runs$/, runs.render],
  [/^#\/ranking$/, ranking.render],
];

let leave = null;
let generation = 0;

async function route() {
  if (leave) leave();
  leave = null;
  const hash = location.hash || "#/models";
  const main = document.getElementById("page");
  const mine = ++generation;
  const path = hash.split("?")[0];
  document.querySelectorAll("nav a").forEach((a) => a.setAttribute("aria-current", path.startsWith(a.getAttribute("href")) ? "page" : "false"));
  const found = ROUTES.find(([re]) => re.test(path));
  if (!found) {
    main.innerHTML = `<p>No page ${hash}.</p>`;
    return;
  }
  const params = path.match(found[0]).slice(1);
  main.innerHTML = "<p>Loading…</p>";
  main.dataset.page = path.split("/")[1];
  main.dataset.ready = "false";
  try {
    const stop = await found[1](main, ...params);
    if (mine !== generation) {
      if (typeof stop === "function") stop();
      return;
    }
    leave = typeof stop === "function" ? stop : null;
  } catch (e) {
    if (mine !== generation) return;
    main.innerHTML = e instanceof ApiError && e.status === 401
      ? `<div class="error" role="alert"><p>${e.message}</p><p>Enter the tenant's API key above.</p></div>`
      : errorBox(e);
  }
  main.dataset.ready = "true";
}

function showKeyState() {
  document.getElementById("key-state").textContent = apiKey() ? "key set for this tab" : "no key (loopback servers may not need one)";
}

document.getElementById("key-form").addEventListener("submit", (ev) => {
  ev.preventDefault();
  const input = document.getElementById("key-input");
  setApiKey(input.value.trim());
  input.value = "";
  showKeyState();
  route();
});
document.getElementById("key-forget").addEventListener("click", () => {
  setApiKey("");
  showKeyState();
  route();
});
window.addEventListener("hashchange", route);
showKeyState();
route();
