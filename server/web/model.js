// One model (?id=...): its shape, encoding and per-output errors, and a
// scene with the exact beams against the network's; for a controller, its
// closed-loop rollouts instead.
"use strict";

const modelId = param("id");

function fact(list, name, value) {
  list.append(el("dt", name), el("dd", value));
}

async function render() {
  const form = document.getElementById("pose-form");
  const query = new URLSearchParams();
  for (const name of ["x", "y", "theta", "obstacles"]) {
    const value = form.elements[name].value.trim();
    if (value) query.set(name, value);
  }
  const text = await apiText("/api/models/" + encodeURIComponent(modelId) +
                             "/render?" + query);
  const svg = new DOMParser().parseFromString(text, "image/svg+xml");
  document.getElementById("scene").replaceChildren(
      document.importNode(svg.documentElement, true));
}

async function load() {
  document.getElementById("title").textContent = modelId;
  if (!modelId) {
    showError("No model: open this page as /model.html?id=ID");
    return;
  }
  const model = await api("/api/models/" + encodeURIComponent(modelId));
  const facts = document.getElementById("facts");
  facts.replaceChildren();
  const kind = enumName(model.kind, "EMULATOR_KIND_");
  fact(facts, "Name", model.display_name || "–");
  fact(facts, "Kind", kind + " (" + (model.task ? "task " + model.task + ", " : "") +
       model.environment + ")");
  fact(facts, "Network", model.network_inputs + " inputs, " +
       model.hidden_layers + " x " + model.hidden_units + " tanh units, " +
       model.network_outputs + " outputs");
  fact(facts, "Queries", model.num_inputs + " inputs (" +
       model.input_names.join(", ") + ") to " + model.num_outputs +
       " outputs");
  const controller = kind === "controller";
  if (!controller) {
    fact(facts, "Encoding", enumName(model.encoding.form, "EMULATOR_FORM_"));
  }
  fact(facts, "Training", enumName(model.algorithm, "ALGORITHM_") +
       (model.preset ? ", preset " + model.preset : "") + ", " +
       num(model.cycles) + " cycles, " + fixed(model.wall_seconds, 1) + " s");
  if (!controller) {
    fact(facts, "rms %", "train " + fixed(model.train_rms_pct, 3) +
         ", test " + fixed(model.test_rms_pct, 3));
  }
  if (model.job_id) {
    const dd = el("dd");
    dd.append(link("/job.html?jobs=" + encodeURIComponent(model.job_id),
                   model.job_id));
    facts.append(el("dt", "Job"), dd);
  }
  document.getElementById("encoding").textContent = JSON.stringify(
      { encoding: model.encoding, spec: model.spec }, null, 2);
  drawBars(document.getElementById("bars"), model.output_names,
           model.test_rms_pct_per_output, " %");
  const sensors = kind === "sensors";
  document.getElementById("scene-section").hidden = !sensors;
  document.getElementById("rollout-section").hidden = !controller;
  document.getElementById("bars-section").hidden = controller;
  if (sensors) await render();
  if (controller) await rollout();
}

// Rolls the controller out on the server (Simulator.Rollout) and draws it.
async function rollout() {
  const form = new FormData(document.getElementById("rollout-form"));
  const params = new URLSearchParams();
  for (const [name, value] of form) {
    if (String(value).trim()) params.set(name, String(value).trim());
  }
  const response = await api("/api/models/" + encodeURIComponent(modelId) +
                             "/rollout?" + params);
  const scenes = (response.trajectories || []).length;
  document.getElementById("rollout-summary").textContent =
      "task " + response.task + " · " + scenes + " scenes · success " +
      fixed(100 * num(response.success_rate), 1) + " % · collisions " +
      fixed(100 * num(response.collision_rate), 1) + " %";
  document.getElementById("rollout").replaceChildren(
      scenes ? rolloutSvg(response, 10) : "");
}

document.getElementById("rollout-form").addEventListener("submit", (event) => {
  event.preventDefault();
  rollout().catch((e) => showError(e.message));
});
document.getElementById("pose-form").addEventListener("submit", (event) => {
  event.preventDefault();
  render().catch((e) => showError(e.message));
});
setupToken(() => load().catch((e) => showError(e.message)));
load().catch((e) => showError(e.message));
