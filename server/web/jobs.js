// The job list: every job and model, refreshed every second.
"use strict";

const selected = new Set();

function updateCompare() {
  const compare = document.getElementById("compare");
  compare.hidden = selected.size < 1;
  compare.href = "/job.html?jobs=" + [...selected].join(",");
}

function jobRow(job) {
  const box = el("input", null, { type: "checkbox" });
  box.checked = selected.has(job.id);
  box.addEventListener("change", () => {
    if (box.checked) selected.add(job.id); else selected.delete(job.id);
    updateCompare();
  });
  const cells = [
    box, link("/job.html?jobs=" + encodeURIComponent(job.id), job.id),
    job.display_name,
    el("span", stateName(job.state),
       { class: "state-" + stateName(job.state) }),
    job.request.preset,
    emulatorOf(job.request), num(job.cycles), fixed(job.train_rms_pct, 3),
    fixed(job.test_rms_pct, 3), fixed(job.elapsed_seconds, 1),
    job.model_id ? link("/model.html?id=" + encodeURIComponent(job.model_id),
                        job.model_id) : "",
  ];
  return tableRow(cells, { "data-job": job.id,
                          "data-state": stateName(job.state) });
}

function modelRow(model) {
  const shape = model.network_inputs + "-" + model.hidden_units + "x" +
      model.hidden_layers + "-" + model.network_outputs;
  const cells = [
    link("/model.html?id=" + encodeURIComponent(model.id), model.id),
    model.display_name, enumName(model.kind, "EMULATOR_KIND_"), shape,
    fixed(model.train_rms_pct, 3), fixed(model.test_rms_pct, 3),
    model.job_id ? link("/job.html?jobs=" + encodeURIComponent(model.job_id),
                        model.job_id) : "",
  ];
  return tableRow(cells, { "data-model": model.id });
}

// Empties the tables: what a rejected token may not see.
function clearTables() {
  window.dashboard.jobs = [];
  document.querySelector("#jobs tbody").replaceChildren();
  document.querySelector("#models tbody").replaceChildren();
  document.getElementById("status").textContent = "";
}

async function refresh() {
  let jobs, models, status;
  try {
    [jobs, models, status] = await Promise.all([
      api("/api/jobs?page_size=200"), api("/api/models?page_size=200"),
      api("/api/status"),
    ]);
  } catch (e) {
    if (e.status === 401 || e.status === 403) clearTables();
    throw e;
  }
  window.dashboard.jobs = jobs.jobs;
  document.querySelector("#jobs tbody").replaceChildren(
      ...jobs.jobs.map(jobRow));
  document.querySelector("#models tbody").replaceChildren(
      ...models.models.map(modelRow));
  document.getElementById("status").textContent =
      "roboemu-server " + status.version + " · " + status.running_jobs +
      " running, " + status.queued_jobs + " queued · " +
      fixed(status.cycles_per_second, 1) + " cycles/s · pool " +
      fixed(100 * status.pool_utilization, 0) + "% busy";
}

setupToken(() => {
  clearTables();
  refresh().catch((e) => showError(e.message));
});
poll(refresh, 1000);
