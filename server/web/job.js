// One or more jobs (?jobs=a,b): their error curves overlaid on one
// log-scale chart, fed live by each job's event stream; per job its
// options, its per-output errors and a stop button.
"use strict";

const TERMINAL = ["SUCCEEDED", "STOPPED", "FAILED", "INTERRUPTED"];
const COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                 "#17becf", "#8c564b", "#e377c2"];

const ids = param("jobs").split(",").map((s) => s.trim()).filter(Boolean);
// Per job: the curve so far, as uPlot columns.
const curves = {};
// Jobs shown in a final state. Answers arrive out of order (the stop
// button's reply, taken while the job still ran, can land after the final
// event), and a finished job must not be shown running again.
const finished = new Set();
// Per job: whether it trains a controller (docs/model.md §10).
const isController = {};
let chart = null;
let dirty = false;

// Positive values only: the y scale is logarithmic.
function positive(value) {
  const n = num(value);
  return Number.isFinite(n) && n > 0 ? n : null;
}

function makeChart() {
  const series = [{ label: "cycle" }];
  ids.forEach((id, i) => {
    const stroke = COLOURS[i % COLOURS.length];
    series.push({ label: id + " train", stroke: stroke, width: 2,
                  spanGaps: true });
    series.push({ label: id + " test", stroke: stroke, width: 1.5,
                  dash: [6, 4], spanGaps: true });
  });
  const box = document.getElementById("chart");
  chart = new uPlot({
    width: Math.max(400, box.clientWidth || 900),
    height: 380,
    series: series,
    scales: { x: { time: false }, y: { distr: 3 } },
    axes: [{ label: "cycle" }, { label: "rms % (controllers: cost)" }],
  }, chartData(), box);
  window.dashboard.chart = chart;
}

function chartData() {
  return uPlot.join(ids.map((id) => {
    const c = curves[id];
    return [c.cycles, c.train, c.test];
  }));
}

// Returns the number of points the chart holds.
window.dashboard.chartPoints = () => (chart ? chart.data[0].length : 0);

// A controller job's points carry its rollout cost where an emulator job's
// carry rms %, and its validation rates, shown beside the chart.
function addPoint(id, point) {
  const c = curves[id];
  c.cycles.push(num(point.cycle));
  c.train.push(positive(point.train_rms_pct) || positive(point.cost));
  c.test.push(positive(point.test_rms_pct));
  window.dashboard.points[id] = c.cycles.length;
  if (isController[id]) {
    panel(id).querySelector(".validation").textContent =
        "validation (analytical model): success " +
        fixed(100 * num(point.success_rate), 1) + " %, collisions " +
        fixed(100 * num(point.collision_rate), 1) + " % at step " +
        num(point.cycle);
  }
  dirty = true;
}

function panel(id) {
  return document.querySelector('section.job[data-job="' + CSS.escape(id) +
                                '"]');
}

function makePanel(id, i) {
  const section = el("section", null, { class: "job", "data-job": id });
  const heading = el("h2");
  const swatch = el("span", "■ ", { class: "swatch" });
  swatch.style.color = COLOURS[i % COLOURS.length];
  const stop = el("button", "Stop", { class: "stop", type: "button" });
  stop.addEventListener("click", async () => {
    try {
      showJob(id, await api("/api/jobs/" + encodeURIComponent(id) + "/stop",
                            "POST"));
    } catch (e) {
      showError(e.message);
    }
  });
  heading.append(swatch, el("span", id), " ",
                 el("span", "", { class: "state" }), " ", stop);
  const options = el("details");
  options.append(el("summary", "Options"), el("pre", "", { class: "options" }));
  section.append(heading, el("p", "", { class: "summary" }),
                 el("p", "", { class: "validation" }), options,
                 el("h3", "Per-output test errors"),
                 el("div", "(when the model is published)", { class: "bars" }));
  return section;
}

async function showJob(id, job) {
  const section = panel(id);
  const state = stateName(job.state);
  if (finished.has(id) && !TERMINAL.includes(state)) return true;
  if (TERMINAL.includes(state)) finished.add(id);
  section.querySelector(".state").textContent = state;
  section.querySelector(".state").className = "state state-" + state;
  section.querySelector(".stop").disabled = TERMINAL.includes(state);
  section.querySelector(".options").textContent =
      JSON.stringify(job.request, null, 2);
  const summary = section.querySelector(".summary");
  const controller = job.request.controller;
  isController[id] = Boolean(controller);
  summary.replaceChildren(
      (job.display_name ? job.display_name + " · " : "") +
      (controller ? "controller, task " + controller.task + " · sensors " +
                        controller.sensors + " · dynamics " +
                        controller.dynamics + " · " + num(job.cycles) +
                        " Adam steps · "
                  : "preset " + (job.request.preset || "–") + " · emulator " +
                        emulatorOf(job.request) + " · " + num(job.cycles) +
                        " cycles · train " + fixed(job.train_rms_pct, 3) +
                        " % · test " + fixed(job.test_rms_pct, 3) + " % · ") +
      fixed(job.elapsed_seconds, 1) + " s" +
      (job.error ? " · " + job.error : ""));
  if (job.model_id) {
    summary.append(" · ", link("/model.html?id=" +
                               encodeURIComponent(job.model_id), job.model_id));
  }
  if (controller) {
    section.querySelector(".bars").textContent =
        "(a controller: its rollouts are on its model page)";
  } else if (job.model_id) {
    const model = await api("/api/models/" + encodeURIComponent(job.model_id));
    drawBars(section.querySelector(".bars"), model.output_names,
             model.test_rms_pct_per_output, " %");
  }
  return TERMINAL.includes(state);
}

// Follows the job's event stream to its end; the stream carries the curve
// and the final job, while a slow poll shows the state changes in between.
async function follow(id) {
  const path = "/api/jobs/" + encodeURIComponent(id);
  let done = await showJob(id, await api(path));
  const refresh = async () => {
    while (!done) {
      await new Promise((resolve) => setTimeout(resolve, 1000));
      if (!done) done = await showJob(id, await api(path));
    }
  };
  refresh().catch((e) => showError(e.message));
  await streamEvents(path + "/events", (type, data) => {
    if (type === "message") {
      addPoint(id, data);
    } else if (type === "final") {
      done = true;
      showJob(id, data).catch((e) => showError(e.message));
    } else if (type === "error") {
      showError(data.error ? data.error.message : "stream error");
    }
  });
}

function start() {
  document.getElementById("title").textContent = ids.join(", ");
  if (!ids.length) {
    showError("No job: open this page as /job.html?jobs=ID[,ID...]");
    return;
  }
  for (const id of ids) {
    curves[id] = { cycles: [], train: [], test: [] };
    window.dashboard.points[id] = 0;
  }
  const list = document.getElementById("jobs");
  list.replaceChildren(...ids.map(makePanel));
  if (!chart) makeChart();
  for (const id of ids) follow(id).catch((e) => showError(e.message));
}

setInterval(() => {
  if (dirty && chart) {
    dirty = false;
    chart.setData(chartData());
  }
}, 250);

setupToken(start);
start();
