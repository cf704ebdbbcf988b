// Shared by the pages: fetch JSON, the control token (kept in this browser's storage),
// and a uPlot chart of force against one x series.
"use strict";
function token() { return localStorage.getItem("rigToken") || ""; }
// The token goes with every request: with [web] view_needs_token viewing needs it too.
// Links and the WebSocket cannot carry a header: withToken() adds it as ?token=.
function authHeaders() { return token() ? { "Authorization": "Bearer " + token() } : {}; }
function withToken(url) { return token() ? url + (url.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token()) : url; }
async function getJSON(url) { const r = await fetch(url, { headers: authHeaders() }); return r.json(); }
async function postJSON(url, body) {
  const h = Object.assign({ "Content-Type": "application/json" }, authHeaders());
  const r = await fetch(url, { method: "POST", headers: h, body: JSON.stringify(body) });
  return { status: r.status, body: await r.json() };
}
function chart(el, xLabel, seriesLabels) {
  const series = [{ label: xLabel }].concat(seriesLabels.map((l, i) => ({
    label: l, stroke: ["#1f77b4", "#999", "#d62728", "#2ca02c", "#9467bd"][i % 5], width: i ? 1 : 2 })));
  return new uPlot({ width: 560, height: 320, scales: { x: { time: false } },
    axes: [{ label: xLabel }, { label: "Force (N)" }], series: series },
    [[]].concat(seriesLabels.map(() => [])), el);
}
function nav() {
  document.body.insertAdjacentHTML("afterbegin",
    '<nav><a href="/">Rig</a><a href="/trials.html">Trials</a><a href="/calibration.html">Calibration</a></nav>');
}
// A number as a person reads it: integers as they are, others to at most 3 decimals.
function fmt(v) { return typeof v === "number" && !Number.isInteger(v) ? String(Number(v.toFixed(3))) : String(v ?? ""); }
function esc(s) { return String(s ?? "").replace(/[&<>"']/g, c => "&#" + c.charCodeAt(0) + ";"); }
