// The page of `dsttr tutor`: everything it shows comes from the JSON API.
"use strict";

const $ = (id) => document.getElementById(id);
const state = { agent: localStorage.getItem("dsttr.agent"), dialogue: localStorage.getItem("dsttr.dialogue"),
                thresholds: { base: 0.5, positive: 0.9 }, concepts: {} };

async function api(method, path, body) {
  const init = { method, headers: {} };
  if (body instanceof FormData) init.body = body;
  else if (body !== undefined) { init.headers["Content-Type"] = "application/json"; init.body = JSON.stringify(body); }
  const r = await fetch(path, init);
  const data = (r.headers.get("content-type") || "").includes("json") ? await r.json() : await r.text();
  if (!r.ok) throw new Error(data && data.error ? data.error : `HTTP ${r.status}`);
  return data;
}

function status(text) { $("status").textContent = text || ""; }

function el(tag, cls, text) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
}

function addTurn(t) {
  const li = el("li", t.speaker + (t.ok ? "" : " failed"));
  li.appendChild(el("span", "who", t.speaker === "T" ? "You" : "Agent"));
  li.appendChild(el("span", "text", t.text));
  if (t.acts && t.acts.length) {
    const acts = el("span", "acts");
    for (const a of t.acts) acts.appendChild(el("span", "act", a));
    li.appendChild(acts);
  }
  if (t.cost) li.appendChild(el("span", "cost", `cost ${t.cost}`));
  if (t.note) li.appendChild(el("span", "note", t.note));
  $("turns").appendChild(li);
  $("turns").scrollTop = $("turns").scrollHeight;
}

function showConfidences(conf) {
  const box = $("confidences");
  box.replaceChildren();
  const byCat = {};
  for (const [word, info] of Object.entries(state.concepts)) (byCat[info.category || "?"] ||= []).push(word);
  for (const word of Object.keys(conf)) if (!state.concepts[word]) (byCat["?"] ||= []).push(word);
  const { base, positive } = state.thresholds;
  for (const [cat, words] of Object.entries(byCat)) {
    box.appendChild(el("div", "category", cat));
    for (const w of words) {
      const p = conf[w];
      const row = el("div", "row");
      row.dataset.concept = w;
      row.appendChild(el("span", "word", w));
      const bar = el("div", "bar");
      const fill = el("div", "fill" + (p === undefined ? " unknown" : p >= positive ? " confident" : ""));
      fill.style.width = `${Math.round(100 * (p || 0))}%`;
      bar.appendChild(fill);
      for (const [cls, v] of [["mark base", base], ["mark", positive]]) {
        const m = el("div", cls); m.style.left = `${100 * v}%`; m.title = `threshold ${v}`; bar.appendChild(m);
      }
      row.appendChild(bar);
      row.appendChild(el("span", "p", p === undefined ? "–" : p.toFixed(2)));
      box.appendChild(row);
    }
  }
  if (!box.children.length) box.appendChild(el("div", "category", "no concepts yet: teach one"));
}

function showCurve(curve) {
  const svg = $("curve");
  const ns = "http://www.w3.org/2000/svg";
  svg.replaceChildren();
  const axis = document.createElementNS(ns, "path");
  axis.setAttribute("d", "M20 10 V100 H295"); axis.setAttribute("stroke", "#999"); axis.setAttribute("fill", "none");
  svg.appendChild(axis);
  const pts = [[0, 0], ...curve];
  const maxN = Math.max(10, ...pts.map((p) => p[0]));
  const xy = pts.map(([n, a]) => `${20 + 275 * n / maxN},${100 - 90 * a}`);
  const line = document.createElementNS(ns, "polyline");
  line.setAttribute("points", xy.join(" ")); line.setAttribute("fill", "none"); line.setAttribute("stroke", "#3c6fb0"); line.setAttribute("stroke-width", "2");
  svg.appendChild(line);
  const label = document.createElementNS(ns, "text");
  label.setAttribute("x", "24"); label.setAttribute("y", "116"); label.setAttribute("font-size", "10");
  label.textContent = curve.length ? `accuracy after every 10 objects (last ${curve[curve.length - 1][1].toFixed(2)})` : "accuracy after every 10 objects";
  svg.appendChild(label);
}

async function refreshAgent() {
  const a = await api("GET", `/api/agents/${state.agent}`);
  state.concepts = a.concepts;
  state.thresholds = a.thresholds;
  $("agent-label").textContent = `agent ${a.agent} · ${a.condition}${a.adaptive ? " (adaptive)" : ""}`;
  $("condition").value = a.condition;
  $("thresholds").textContent = `thin mark: base threshold ${a.thresholds.base}; thick mark: positive threshold ${a.thresholds.positive}`;
  $("objects-seen").textContent = a.objects_seen;
  const known = Object.entries(a.concepts).map(([w, c]) => `${w} (${c.examples})`);
  $("concepts-known").textContent = known.length ? known.join(", ") : "–";
  $("cost").textContent = a.cost;
  $("accuracy").textContent = a.accuracy === null ? (a.test_images ? "after 10 objects" : "no labelled test images") : a.accuracy.toFixed(3);
  showCurve(a.accuracy_curve);
  return a;
}

function showDialogue(d) {
  if (d.dialogue) { state.dialogue = d.dialogue; localStorage.setItem("dsttr.dialogue", d.dialogue); }
  $("object-image").src = d.image;
  $("turns").replaceChildren();
  for (const t of d.turns) addTurn(t);
  showState(d);
}

function showState(r) {
  $("agreed").textContent = r.agreed_pretty || "(nothing agreed yet)";
  showConfidences(r.confidences || {});
  $("text").disabled = r.done; $("send").disabled = r.done;
  $("tree").replaceChildren(); $("tree-link").hidden = true;
  const last = [...$("turns").children].pop();
  const asksNext = last && last.classList.contains("L") && [...last.querySelectorAll(".act")].some((a) => a.textContent === "next");
  if (r.done) status("This object is done: press \"next object\".");
  else if (r.pending_word) status(`The agent is learning the word "${r.pending_word}": answer its question, or tell it ("${r.pending_word} is a colour", "${r.pending_word} is a shape").`);
  else if (asksNext) status("The agent is sure of this object and asks for the next one: press \"next object\", or tell it what this is.");
  else status("");
}

async function newDialogue(form) {
  status(form ? "Looking at your photo…" : "Fetching the next object…");
  const d = await api("POST", `/api/agents/${state.agent}/dialogues`, form || {});
  state.dialogue = d.dialogue; localStorage.setItem("dsttr.dialogue", d.dialogue);
  await refreshAgent();
  showDialogue(d);
  $("text").focus();
}

async function newAgent() {
  const a = await api("POST", "/api/agents", { condition: $("condition").value });
  state.agent = a.agent; localStorage.setItem("dsttr.agent", a.agent);
  await newDialogue();
}

async function say(event) {
  event.preventDefault();
  const text = $("text").value.trim();
  if (!text) return;
  $("send").disabled = true;
  status("The agent is thinking…");
  try {
    const r = await api("POST", `/api/dialogues/${state.dialogue}/turns`, { text });
    $("text").value = "";
    await refreshAgent();
    for (const t of r.turns) addTurn(t);
    showState(r);
    if (r.error) status(r.error);
  } catch (e) { status(e.message); $("send").disabled = false; }
}

async function start() {
  const asked = new URLSearchParams(location.search).get("agent");  // /?agent=ID continues that agent
  if (asked && asked !== state.agent) { state.agent = asked; state.dialogue = null; }
  try {
    let agent = null;
    if (state.agent) {
      try { agent = await refreshAgent(); localStorage.setItem("dsttr.agent", state.agent); } catch (e) { state.agent = null; }
    }
    if (!state.agent) return await newAgent();
    state.dialogue = state.dialogue || agent.dialogue;  // the agent's open dialogue, if any
    if (state.dialogue) {
      try { const d = await api("GET", `/api/dialogues/${state.dialogue}`); if (d.agent === state.agent) return showDialogue(d); }
      catch (e) { /* gone: start a new one */ }
    }
    await newDialogue();
  } catch (e) { status(e.message); }
}

$("say").addEventListener("submit", say);
$("next-object").addEventListener("click", () => newDialogue().catch((e) => status(e.message)));
$("new-agent").addEventListener("click", () => newAgent().catch((e) => status(e.message)));
$("upload").addEventListener("change", (ev) => {
  const file = ev.target.files[0];
  if (!file) return;
  const form = new FormData(); form.append("image", file);
  newDialogue(form).catch((e) => status(e.message));
  ev.target.value = "";
});
$("show-tree").addEventListener("click", async () => {
  try {
    const r = await fetch(`/api/dialogues/${state.dialogue}/tree`);
    if (!r.ok) throw new Error((await r.json()).error);
    $("tree").innerHTML = await r.text();
    $("tree-link").href = `/api/dialogues/${state.dialogue}/tree`; $("tree-link").hidden = false;
  } catch (e) { $("tree").textContent = e.message; }
});
start();
