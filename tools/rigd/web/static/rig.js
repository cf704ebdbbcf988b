// The rig page: instruments and storage from /api/status (1 Hz), the running trial and
// its live force-displacement and force-time plots from the /ws event stream (every
// point of the trial arrives, batched at 20 Hz; the plots redraw on each batch).
"use strict";
nav();
const fd = chart(document.getElementById("fd"), "Depth (mm)", ["Force"]);
const ft = chart(document.getElementById("ft"), "Time (s)", ["Force"]);
const live = { trial: null, t: [], d: [], f: [], points: 0, latencies: [], last: null };
window.rigLive = live;  // read by the browser test (tests/browser)

function row(name, v) { return "<tr><th>" + esc(name) + "</th><td>" + v + "</td></tr>"; }
function state(ok, text) { return '<span class="' + (ok ? "ok" : "bad") + '">' + esc(text) + "</span>"; }
async function refreshStatus() {
  const s = await getJSON("/api/status");
  const i = s.indicator, st = s.stand;
  document.getElementById("instruments").innerHTML =
    row("Indicator", state(i.answering, i.answering ? `${i.frame_rate_hz.toFixed(0)} frames/s, ${i.force_n?.toFixed(2)} N` : "missing " + i.error)) +
    row("Stand", state(st.answering, st.answering ? `${st.travel_mm?.toFixed(2)} mm` : "missing " + st.error)) +
    row("Storage", state(!s.storage.failing, storageText(s.storage))) + row("State", esc(s.state));
  const t = s.trial;
  document.getElementById("trial").innerHTML = t ?
    `trial ${t.id} (${esc(t.method)}): ${esc(t.phase)}, depth ${t.depth_mm.toFixed(2)} mm, force ${t.force_n.toFixed(2)} N, peak ${Math.max(peak(), Math.abs(t.force_n)).toFixed(2)} N` :
    (s.last_trial ? `last trial <a href="/trial.html?id=${s.last_trial.id}">${s.last_trial.id}</a>: ${esc(s.last_trial.status)} ${esc(s.last_trial.reason)}` : "no trial running");
}
// rigd's storage state as one line: what fails, where it writes, what waits, how fast.
function storageText(s) {
  const known = ["ok", "failing", "error", "database", "pending", "commit_p99_ms"];
  const parts = [];
  if (s.error) parts.push(s.error);
  if (s.database) parts.push(s.database);
  if (s.pending !== undefined) parts.push(`${s.pending} samples pending`);
  if (s.commit_p99_ms !== undefined) parts.push(`commit p99 ${fmt(s.commit_p99_ms)} ms`);
  for (const [k, v] of Object.entries(s)) if (!known.includes(k)) parts.push(`${k.replace(/_/g, " ")}: ${fmt(v)}`);
  return parts.join(" · ");
}
function peak() { return live.f.reduce((m, v) => Math.max(m, Math.abs(v)), 0); }

function onEvent(ev) {
  if (ev.event === "points") {
    if (live.trial !== ev.trial_id) Object.assign(live, { trial: ev.trial_id, t: [], d: [], f: [], points: 0 });
    for (const p of ev.points) { live.t.push(p[0]); live.d.push(p[1]); live.f.push(p[2]); }
    live.points += ev.points.length;
    live.last = ev.points[ev.points.length - 1];
    fd.setData([live.d, live.f]);
    ft.setData([live.t, live.f]);
    // Frame arrival at rigd (wall clock, the same host) to drawn: the batch's oldest point.
    live.latencies.push(Date.now() - ev.first_arrival_unix_ms);
  } else if (ev.event === "finished") {
    live.finished = ev;
    refreshStatus();
  }
}
function connect() {
  const ws = new WebSocket((location.protocol === "https:" ? "wss://" : "ws://") + location.host + withToken("/ws"));
  ws.onmessage = m => onEvent(JSON.parse(m.data));
  ws.onclose = () => setTimeout(connect, 1000);
}

async function loadCatalogue() {
  const c = await getJSON("/api/catalogue");
  document.getElementById("specimen").innerHTML = c.specimens.map(s =>
    `<option value="${s.id}">${s.id}: ${esc(s.label)} (${esc(s.texture)}, ${s.water_content_pct} %)</option>`).join("");
  document.getElementById("method").innerHTML = c.methods.map(m => `<option>${esc(m)}</option>`).join("");
}
function say(r) {
  document.getElementById("message").textContent = r.body.ok ? "" : `refused (${r.status}): ${r.body.error}`;
}
document.getElementById("token").value = token();
document.getElementById("token").onchange = e => localStorage.setItem("rigToken", e.target.value);
document.getElementById("start").onsubmit = async e => {
  e.preventDefault();
  say(await postJSON("/api/start", { specimen_id: Number(document.getElementById("specimen").value),
                                     method: document.getElementById("method").value }));
};
document.getElementById("abortButton").onclick = async () => say(await postJSON("/api/abort", { reason: "aborted from the web page" }));
loadCatalogue(); refreshStatus(); setInterval(refreshStatus, 1000); connect();
