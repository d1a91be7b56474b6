// The controls: θ's sliders, the learner choice, files, the share link, and the wiring of
// every button and field to the rest.
"use strict";
scriptLoaded("controls");

// ---------- settings, sliders, persistence ----------
/** Shows a loaded checkpoint's hyper-parameters in the learner choice: its preset, or "checkpoint". */
function showLearner(params) {
  const same = (a) => Object.keys(a).length === Object.keys(params).length && Object.keys(a).every((k) => a[k] === params[k]);
  let name = Object.keys(page.learners).find((n) => same(page.learners[n]));
  if (!name) {
    name = "checkpoint";
    let option = $("learner").querySelector('option[value="checkpoint"]');
    if (!option) $("learner").append(option = Object.assign(document.createElement("option"), { value: name, textContent: "the checkpoint's" }));
    option.title = JSON.stringify(params);
    page.learners[name] = params;
  }
  page.settings.learner = name;
  $("learner").value = name;
  persist();
}

// The learner choice's words for the batch learners (the paper's learner's presets go by
// their names).
const BATCH_LEARNER_LABELS = { "cma-es": "CMA-ES", nac: "natural actor-critic" };

function buildLearnerChoice() {
  for (const name of page.batchLearners) {
    const label = (BATCH_LEARNER_LABELS[name] ?? name) + (name === page.batchLearners[0] ? " (recommended)" : "");
    $("learner").append(Object.assign(document.createElement("option"), { value: name, textContent: label, title: `train --learner ${name}, its default settings` }));
  }
  for (const [name, params] of Object.entries(page.learners)) {
    const option = document.createElement("option");
    Object.assign(option, { value: name, textContent: `paper's actor-critic: ${name}`, title: JSON.stringify(params) });
    $("learner").append(option);
  }
}

/** The shipped walkers (thetas/) join the preset list, before "custom". */
function buildPresetChoice() {
  const custom = $("preset").querySelector('option[value="custom"]');
  for (const [stem, file] of Object.entries(SHIPPED_WALKERS)) {
    const option = Object.assign(document.createElement("option"), { value: stem, textContent: `${stem} (shipped walker)`, title: `thetas/${stem}.json: ${file.run ? file.run.command : ""}` });
    $("preset").insertBefore(option, custom);
  }
}

function buildSliders() {
  const box = $("sliders");
  const rows = THETA_LABELS.map((label, i) => ({ id: "theta-" + (i + 1), label, min: i === 8 ? 0 : THETA_RANGE.min, max: i === 8 ? 0.2 : THETA_RANGE.max, step: i === 8 ? 0.001 : THETA_RANGE.step }));
  rows.push({ id: "u0", label: "u0 (drive)", min: 0, max: 10, step: 0.05 });
  rows.push({ id: "slope", label: "slope (°)", min: -6, max: 6, step: 0.1 });
  for (const r of rows) {
    const lab = document.createElement("label");
    lab.htmlFor = r.id;
    lab.textContent = r.label;
    const input = document.createElement("input");
    Object.assign(input, { type: "range", id: r.id, min: r.min, max: r.max, step: r.step });
    const out = document.createElement("output");
    out.id = r.id + "-value";
    input.addEventListener("input", () => onSliderInput(r.id, Number(input.value)));
    box.append(lab, input, out);
  }
}

function syncSliders() {
  page.settings.theta.forEach((v, i) => setSlider("theta-" + (i + 1), v));
  setSlider("u0", page.settings.u0);
  setSlider("slope", page.settings.slope);
  $("preset").value = page.settings.preset;
  $("posture").value = page.settings.posture;
  $("custom-offsets").hidden = page.settings.posture !== "custom";
  $("offset-right").value = String(page.settings.legOffsets[0]); // a checkpoint's: the shortest exact decimals
  $("offset-left").value = String(page.settings.legOffsets[1]);
  $("slope-form").value = slopeFormOf(page.settings.incline, page.settings.anglesFrom);
  $("slope-start").value = String(page.settings.slopeStart);
  $("fall-height").value = String(page.settings.fallHeight);
  $("fall-thigh-angle").value = page.settings.fallThighAngle === null ? "" : String(page.settings.fallThighAngle);
  $("ground").value = String(page.settings.rough);
  lockLearnerControls();
  $("learner").value = page.settings.learner;
}

function setSlider(id, v) {
  $(id).value = String(v);
  $(id + "-value").textContent = Number(v).toFixed(id === "theta-9" ? 3 : 2);
}

function onSliderInput(id, v) {
  if (id === "u0") page.settings.u0 = v;
  else if (id === "slope") page.settings.slope = v;
  else page.settings.theta[Number(id.split("-")[1]) - 1] = v;
  if (id !== "slope" && id !== "u0") page.settings.preset = "custom";
  setSlider(id, v);
  $("preset").value = page.settings.preset;
  page.trainerFresh = true;
  if (id === "u0" || id === "slope") resetWalker(); else page.walker.setTheta(new Float64Array(page.settings.theta));
  persist();
}

function applyTheta(theta, { fromTrainer = false } = {}) {
  page.settings.theta = theta.slice(0, 9);
  page.settings.preset = "custom";
  syncSliders();
  if (page.walker) page.walker.setTheta(new Float64Array(page.settings.theta));
  if (!fromTrainer) page.trainerFresh = true;
  persist();
}

// ---------- files, PNG, link ----------
function download(name, text, type = "application/json") {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  document.body.append(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

function readJsonFile(input, onJson) {
  const file = input.files && input.files[0];
  if (!file) return;
  const reader = new FileReader();
  reader.onload = () => {
    input.value = "";
    let json;
    try { json = JSON.parse(reader.result); } catch (e) { showError(`${file.name}: not valid JSON (${e.message}); nothing was changed`); return; }
    try { onJson(json, reader.result, file.name); } catch (e) { showError(`${file.name}: ${e.message}; nothing was changed`); }
  };
  reader.onerror = () => showError(`${file.name}: could not be read`);
  reader.readAsText(file);
}

function thetaFromJson(json) {
  const t = Array.from(wasm_bindgen.thetaOfFile(JSON.stringify(json))); // read and checked by the core
  if (Number.isNaN(t[8])) t[8] = page.settings.theta[8];
  return t;
}

function shareLink() {
  const hash = `theta=${page.settings.theta.map((v) => +v.toFixed(4)).join(",")}&u0=${page.settings.u0}&slope=${page.settings.slope}&slope_start=${page.settings.slopeStart}&incline=${Number(page.settings.incline)}&angles_from=${page.settings.anglesFrom}&posture=${page.settings.posture}`
    + (page.settings.posture === "custom" ? `&leg_offsets=${page.settings.legOffsets.join(",")}` : "") + `&fall_height=${page.settings.fallHeight}`
    + (page.settings.fallThighAngle === null ? "" : `&fall_thigh_angle=${page.settings.fallThighAngle}`)
    + (page.settings.rough > 0 ? `&rough=${page.settings.rough}` : "");
  history.replaceState(null, "", "#" + hash);
  const field = $("share-url");
  field.hidden = false;
  field.value = location.href;
  field.select();
  if (navigator.clipboard) navigator.clipboard.writeText(location.href).catch(() => {});
}

// ---------- wiring ----------
/** A number field of the model, in `unit`: on a change, `problem(value, text)` says what is
 * wrong with it (or null); then the field keeps `current()` and a message says why, else
 * `apply(value)` and the walker starts again on the new model. An empty field is `empty`
 * (NaN: refused; null: none, shown as "none"). */
function modelField(id, unit, current, problem, apply, empty = NaN) {
  $(id).onchange = () => {
    const field = $(id), v = field.value === "" ? empty : Number(field.value);
    const why = problem(v, field.value);
    if (why) {
      const kept = current();
      showError(`${why}; it stays ${kept === null ? "none" : kept + unit}`);
      field.value = kept === null ? "" : String(kept);
      return;
    }
    clearError();
    apply(v);
    page.trainerFresh = true;
    resetWalker();
    persist();
  };
}

function wire() {
  $("play").onclick = () => { if (page.walker.fallen()) resetWalker(); setPlaying(!page.playing); };
  $("step").onclick = () => { setPlaying(false); stepWalker(1); updateReadouts(); draw(); };
  $("reset").onclick = () => { resetWalker(); updateReadouts(); };
  $("push").onclick = () => { try { page.walker.push(0.5); } catch (e) { showError(e.message); } };
  $("perturb").onchange = resetWalker;
  $("posture").onchange = () => {
    page.settings.posture = $("posture").value;
    $("custom-offsets").hidden = page.settings.posture !== "custom";
    page.trainerFresh = true;
    resetWalker();
    persist();
  };
  $("ground").onchange = () => {
    page.settings.rough = Number($("ground").value);
    lockLearnerControls();
    page.trainerFresh = true;
    resetWalker();
    persist();
  };
  $("slope-form").onchange = () => {
    Object.assign(page.settings, SLOPE_FORMS[$("slope-form").value]);
    lockLearnerControls();
    page.trainerFresh = true;
    resetWalker();
    persist();
  };
  const withOffset = (i, v) => page.settings.legOffsets.map((old, k) => (k === i ? v : old));
  for (const [id, i] of [["offset-right", 0], ["offset-left", 1]]) {
    modelField(id, "", () => page.settings.legOffsets[i], (v) => legOffsetsError(withOffset(i, v)),
      (v) => { page.settings.legOffsets = withOffset(i, v); });
  }
  modelField("slope-start", " m", () => page.settings.slopeStart,
    (v, text) => (Number.isFinite(v) ? null : `slope start: enter a position in metres, got ${JSON.stringify(text)}`),
    (v) => { page.settings.slopeStart = v; });
  modelField("fall-height", " m", () => page.settings.fallHeight,
    (v, text) => (fallHeightError(v) === null ? null : `fall height: enter a height above 0 m, got ${JSON.stringify(text)}`),
    (v) => { page.settings.fallHeight = v; });
  modelField("fall-thigh-angle", " rad", () => page.settings.fallThighAngle,
    (v, text) => (fallThighAngleError(v) === null ? null : `thigh limit: enter an angle above 0 rad, or nothing for none, got ${JSON.stringify(text)}`),
    (v) => { page.settings.fallThighAngle = v; }, null);
  $("learner").onchange = () => {
    page.settings.learner = $("learner").value;
    page.trainerFresh = true;
    persist();
  };
  $("preset").onchange = () => {
    const p = $("preset").value;
    if (p in SHIPPED_WALKERS) {
      // A shipped walker is a θ file: its θ9 and model come with it.
      try { applyThetaFile(SHIPPED_WALKERS[p]); } catch (e) { showError(`thetas/${p}.json: ${e.message}`); return; }
      page.settings.preset = p;
      syncSliders();
      persist();
      return;
    }
    page.settings.theta = page.presets[p].concat([page.settings.theta[8]]);
    page.settings.preset = p;
    syncSliders();
    page.trainerFresh = true;
    resetWalker();
    persist();
  };
  $("save-theta").onclick = () => {
    const choices = { u0: page.settings.u0, slope: page.settings.slope, slope_start: page.settings.slopeStart, incline: page.settings.incline, angles_from: page.settings.anglesFrom, posture: page.settings.posture, leg_offsets: Array.from(legOffsets()), fall_height: page.settings.fallHeight, fall_thigh_angle: page.settings.fallThighAngle, rough: page.settings.rough };
    // Written and checked by the core, the one that reads it back.
    try { download("cpg-biped-theta.json", wasm_bindgen.pageThetaFile(Float64Array.from(page.settings.theta), JSON.stringify(choices))); } catch (e) { showError(`Save θ: ${e.message}`); }
  };
  $("load-theta").onchange = (ev) => readJsonFile(ev.target, applyThetaFile);
  $("save-checkpoint").onclick = () => {
    if (isBatch(page.settings.learner) && page.batch) download("cpg-biped-checkpoint.json", page.batch.learning.checkpoint());
    else page.worker.postMessage({ type: "checkpoint" });
  };
  $("load-checkpoint").onchange = (ev) => readJsonFile(ev.target, (json, text) => {
    if (!json || typeof json.format !== "string" || !json.format.startsWith("cpg-biped-")) throw new Error("not a cpg-biped learner checkpoint");
    if (json.format !== "cpg-biped-learner-checkpoint") { loadBatchCheckpoint(text); return; }
    const best = bestWindow();
    if (best === null) return;
    if (page.training) toggleTraining();
    clearError();
    page.worker.postMessage({ type: "load", json: text, bestWindow: best });
  });
  $("train-toggle").onclick = toggleTraining;
  $("learn").onclick = learnToWalk;
  $("reset-critic").onclick = () => page.worker.postMessage({ type: "resetCritic" });
  $("use-best").onclick = () => {
    if (isBatch(page.settings.learner) && page.batch) { useRecommended(); return; }
    if (page.bestStretch) applyTheta(page.bestStretch.theta);
    resetWalker();
  };
  $("test").onclick = toggleTest;
  $("png").onclick = () => $("scene").toBlob((b) => {
    const a = document.createElement("a");
    a.href = URL.createObjectURL(b);
    a.download = `cpg-biped-t${page.walker.time().toFixed(2)}.png`;
    a.click();
  });
  $("share").onclick = shareLink;
  document.addEventListener("keydown", (e) => {
    if (e.target.tagName === "INPUT" && e.target.type !== "range") return;
    if (e.key === " ") { e.preventDefault(); $("play").click(); }
    else if (e.key === ".") $("step").click();
    else if (e.key === "r") $("reset").click();
    else if (e.key === "p") $("push").click();
    else if (e.key === "t") $("train-toggle").click();
  });
}

/** A batch learner's checkpoint (CMA-ES or the natural actor-critic, the CLI's or the page's):
 * the learner continues from it on its own model, as `train --resume` does. */
function loadBatchCheckpoint(text) {
  const learning = wasm_bindgen.Learning.fromCheckpoint(text); // throws: shown by readJsonFile
  if (page.training) toggleTraining();
  clearError();
  page.worker.postMessage({ type: "stop" });
  clearCurves();
  showBest(null);
  newBatch(learning);
  page.trainerFresh = false;
  page.settings.learner = learning.name();
  $("learner").value = page.settings.learner;
  showModel(learning.pageModel() ?? null, "the checkpoint trains on a model the page has no controls for (its own terrain, posture or parameters): the learner keeps it, while the walker and the test task use the page's settings");
  applyTheta(Array.from(learning.recommended()), { fromTrainer: true });
  $("episodes").textContent = String(learning.episodes());
  resetWalker();
  showBatchStatus("stopped");
}

/** Takes a θ file (the page's "Save θ", the CLI's best.json or tested.json, a checkpoint, or
 * a shipped walker): its θ, and the model members it carries. */
function applyThetaFile(json) {
  const theta = thetaFromJson(json);
  // The CLI's θ files (best.json, tested.json, a checkpoint) carry the model they came from:
  // the controls take it after the page's own members below (null: the page cannot show it).
  const cliModel = json.model === undefined ? undefined : wasm_bindgen.pageModelOfParams(JSON.stringify(json.model)) ?? null;
  const u0 = json.u0 ?? page.settings.u0, slope = json.slope ?? page.settings.slope;
  // Files saved before the posture or slope-form choice carry none: keep the current one.
  // A file with an incline but no angles_from was saved before that choice: slope normal.
  const posture = json.posture ?? page.settings.posture, incline = json.incline ?? page.settings.incline;
  const anglesFrom = json.angles_from ?? (json.incline === undefined ? page.settings.anglesFrom : "slope-normal");
  // A file with a slope but no slope_start was saved before that choice: docs/model.md's start.
  const slopeStart = json.slope_start ?? (json.slope === undefined ? page.settings.slopeStart : wasm_bindgen.defaultSlopeStart());
  if (!Number.isFinite(u0) || !Number.isFinite(slope) || Math.abs(slope) > 6) throw new Error("u0 and slope must be numbers, |slope| <= 6");
  if (!Number.isFinite(slopeStart)) throw new Error(`slope_start must be a number of metres, got ${JSON.stringify(slopeStart)}`);
  // A file with u0 but no fall_height was saved before that choice: docs/model.md's height.
  const fallHeight = json.fall_height ?? (json.u0 === undefined ? page.settings.fallHeight : wasm_bindgen.defaultFallHeight());
  const fallProblem = fallHeightError(fallHeight, "fall_height");
  if (fallProblem) throw new Error(fallProblem);
  // null is none; a file with u0 but no fall_thigh_angle was saved before the limit: none.
  const fallThighAngle = "fall_thigh_angle" in json ? json.fall_thigh_angle : (json.u0 === undefined ? page.settings.fallThighAngle : null);
  const thighProblem = fallThighAngleError(fallThighAngle, "fall_thigh_angle");
  if (thighProblem) throw new Error(thighProblem);
  if (typeof incline !== "boolean") throw new Error(`incline must be true or false, got ${JSON.stringify(incline)}`);
  const anglesProblem = anglesFromError(incline, anglesFrom);
  if (anglesProblem) throw new Error(anglesProblem);
  if (!POSTURES.includes(posture)) throw new Error(`posture must be one of ${POSTURES.join(", ")}, got ${JSON.stringify(posture)}`);
  // A file's custom posture needs its offsets; the other two have theirs, and a file with
  // no posture keeps the page's, offsets and all.
  const offsets = json.posture === "custom" ? json.leg_offsets : page.settings.legOffsets;
  const offsetsProblem = legOffsetsError(offsets);
  if (offsetsProblem) throw new Error(offsetsProblem);
  // A file with u0 but no rough was saved before rough ground: the slope.
  const rough = json.rough ?? (json.u0 === undefined ? page.settings.rough : 0);
  if (!ROUGH_AMPLITUDES.includes(rough)) throw new Error(`rough must be one of ${ROUGH_AMPLITUDES.join(", ")} m, got ${JSON.stringify(rough)}`);
  clearError();
  page.settings.rough = rough;
  page.settings.u0 = u0; page.settings.slope = slope; page.settings.slopeStart = slopeStart; page.settings.incline = incline; page.settings.anglesFrom = anglesFrom; page.settings.posture = posture; page.settings.legOffsets = offsets.slice(); page.settings.fallHeight = fallHeight; page.settings.fallThighAngle = fallThighAngle;
  if (cliModel !== undefined) showModel(cliModel, "the θ file comes from a model the page has no controls for (its own terrain, posture or parameters): its θ is loaded, and the walker and the test task use the page's settings");
  applyTheta(theta); // syncs the controls, posture and slope form included
  resetWalker();
}
