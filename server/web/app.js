// Shared by every dashboard page: the bearer token, JSON requests, the
// event stream reader and formatting. Pages keep their live state in
// window.dashboard, which the browser tests read.
"use strict";

const TOKEN_KEY = "roboemu.token";

window.dashboard = { points: {}, errors: [], jobs: [] };

function token() {
  return sessionStorage.getItem(TOKEN_KEY) || "";
}

function headers() {
  const t = token();
  return t ? { Authorization: "Bearer " + t } : {};
}

// Shows (or, with an empty text, hides) the page's error banner.
function showError(text) {
  const box = document.getElementById("error");
  if (!box) return;
  box.textContent = text;
  box.hidden = !text;
  if (text) window.dashboard.errors.push(text);
}

// Throws an Error with the server's message (and .status) for a failed
// response; a 401 also asks for a token.
async function check(response) {
  if (response.ok) return response;
  let message = response.status + " " + response.statusText;
  try {
    const body = await response.json();
    if (body.error && body.error.message) message = body.error.message;
  } catch (e) {
    // Not JSON: keep the status line.
  }
  if (response.status === 401) {
    message = "Not authorised (" + message + "): enter a valid token above.";
  }
  const error = new Error(message);
  error.status = response.status;
  throw error;
}

// Returns the parsed JSON of GET (or `method`) `path`.
async function api(path, method, body) {
  const init = { method: method || "GET", headers: headers() };
  if (body !== undefined) {
    init.body = JSON.stringify(body);
    init.headers["Content-Type"] = "application/json";
  }
  const response = await check(await fetch(path, init));
  showError("");
  return response.json();
}

// Returns the text of GET `path` (an SVG, say).
async function apiText(path) {
  const response = await check(await fetch(path, { headers: headers() }));
  return response.text();
}

// Reads the Server-Sent Events of `path` with fetch, since EventSource
// cannot send the Authorization header; calls onEvent(type, data) for each
// ("message" when the event names no type). Resolves when the stream ends.
async function streamEvents(path, onEvent) {
  const response = await check(await fetch(path, { headers: headers() }));
  const reader = response.body.getReader();
  const decoder = new TextDecoder();
  let buffer = "";
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    buffer += decoder.decode(value, { stream: true });
    let end;
    while ((end = buffer.indexOf("\n\n")) >= 0) {
      const block = buffer.slice(0, end);
      buffer = buffer.slice(end + 2);
      let type = "message";
      const data = [];
      for (const line of block.split("\n")) {
        if (line.startsWith("event: ")) type = line.slice(7);
        else if (line.startsWith("data: ")) data.push(line.slice(6));
      }
      if (data.length) onEvent(type, JSON.parse(data.join("\n")));
    }
  }
}

// Adds the token form to the page's header; `onChange` runs after a new
// token is saved.
function setupToken(onChange) {
  const form = el("form", null, { id: "token-form" });
  const label = el("label", "Token ");
  const input = el("input", null,
                   { id: "token", type: "password", autocomplete: "off" });
  label.append(input);
  form.append(label, " ", el("button", "Use", { type: "submit" }));
  document.querySelector("header").append(form);
  input.value = token();
  form.addEventListener("submit", (event) => {
    event.preventDefault();
    sessionStorage.setItem(TOKEN_KEY, input.value.trim());
    showError("");
    if (onChange) onChange();
  });
}

function param(name) {
  return new URLSearchParams(location.search).get(name) || "";
}

// int64 fields arrive as strings and NaN as "NaN": both become numbers.
function num(value) {
  return value === undefined || value === null ? NaN : Number(value);
}

function fixed(value, digits) {
  const n = num(value);
  return Number.isFinite(n) ? n.toFixed(digits) : "–";
}

function stateName(state) {
  return String(state || "").replace(/^JOB_STATE_/, "");
}

function enumName(value, prefix) {
  return String(value || "").replace(prefix, "").toLowerCase();
}

// Returns the emulator a job trains: the request's, or its preset's.
function emulatorOf(request) {
  if (!request) return "";
  if (request.controller) return "controller " + request.controller.task;
  if (request.standard_emulator) return request.standard_emulator;
  if (request.custom_emulator) {
    return request.custom_emulator.name ||
        request.custom_emulator.base || "custom";
  }
  return request.preset ? "(preset)" : "";
}

// Returns an element `tag` with `text` and optional attributes.
function el(tag, text, attributes) {
  const node = document.createElement(tag);
  if (text !== undefined && text !== null) node.textContent = text;
  for (const [key, value] of Object.entries(attributes || {})) {
    node.setAttribute(key, value);
  }
  return node;
}

// Returns a <tr> of `cells` (nodes or text).
function tableRow(cells, attributes) {
  const row = el("tr", null, attributes);
  for (const cell of cells) {
    const td = el("td");
    if (cell instanceof Node) td.append(cell); else td.textContent = cell;
    row.append(td);
  }
  return row;
}

function link(href, text) {
  return el("a", text, { href: href });
}

// Draws horizontal bars, one per `values` entry, labelled by `names`.
function drawBars(container, names, values, unit) {
  container.replaceChildren();
  const finite = values.map(num).filter(Number.isFinite);
  const max = Math.max(1e-12, ...finite);
  values.forEach((value, i) => {
    const row = el("div", null, { class: "bar-row" });
    row.append(el("span", names[i] || "output " + i, { class: "bar-name" }));
    const track = el("span", null, { class: "bar-track" });
    const bar = el("span", null, { class: "bar" });
    bar.style.width = (100 * Math.max(0, num(value)) / max) + "%";
    track.append(bar);
    row.append(track, el("span", fixed(value, 3) + unit,
                          { class: "bar-value" }));
    container.append(row);
  });
}

// Calls `fn` now and every `ms` milliseconds after it settles, showing its
// errors in the banner.
function poll(fn, ms) {
  const run = async () => {
    try {
      await fn();
    } catch (e) {
      showError(e.message);
    }
    setTimeout(run, ms);
  };
  run();
}
