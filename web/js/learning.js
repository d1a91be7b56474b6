// Learning and the test task: the actor-critic's worker, the pool of workers that runs a
// batch learner's walks, and the messages they send back.
"use strict";

function startWorker(module) {
  const src = CPG_GLUE_SRC + "\n;(" + workerMain.toString() + ")();\n";
  const url = URL.createObjectURL(new Blob([src], { type: "text/javascript" }));
  worker = new Worker(url);
  worker.onmessage = onWorkerMessage;
  worker.onerror = (e) => showError("training worker: " + e.message);
  worker.postMessage({ type: "init", module });
}

function onWorkerMessage(ev) {
  const m = ev.data;
  if (m.type === "episodes") {
    for (const r of m.records) {
      curve.push({ episode: r.episode, cost: r.mean_cost, steps: r.steps, theta: r.theta });
    }
    if (curve.length > 20000) curve = curve.filter((_, i) => i % 2 === 0);
    $("episodes").textContent = String(m.episodes);
    const now = performance.now();
    epsWindow.push({ t: now, n: m.records.length });
    epsWindow = epsWindow.filter((e) => now - e.t < 3000);
    const span = Math.max(250, now - epsWindow[0].t);
    const n = epsWindow.reduce((a, e) => a + e.n, 0);
    $("eps-rate").textContent = (1000 * n / span).toFixed(0);
    // Episodes finished after a stop still reach the curves; their θ does not overwrite a θ
    // or model the user chose since (trainerFresh).
    if (training || !trainerFresh) applyTheta(m.theta, { fromTrainer: true });
    showBest(m.best);
    drawCurves();
  } else if (m.type.startsWith("test")) {
    onTestMessage(m);
  } else if (m.type === "checkpoint") {
    if (!m.json) { showError("no learner yet: start training first"); return; }
    download("cpg-biped-checkpoint.json", m.json);
  } else if (m.type === "loaded") {
    trainerFresh = false;
    curve = [];
    drawCurves();
    showBest(null);
    showLearner(m.learner);
    $("episodes").textContent = String(m.episodes);
    showModel(m.model, "the checkpoint trains on a model the page has no controls for (its own terrain, posture or parameters): the learner keeps it, while the walker and the test task use the page's settings");
    applyTheta(m.theta, { fromTrainer: true });
    resetWalker();
  } else if (m.type === "error") {
    showError(m.message);
    setTraining(false);
  }
}

/** Progress, result, stop or error of the test task `testing` (older runs' are dropped). */
function onTestMessage(m) {
  if (!testing || m.id !== testing.id) return;
  const s = m.summary, limit = testing.limit;
  const counts = s ? `${s.successes} walked ${limit} s (mean ${s.mean_walk_time_s.toFixed(2)} s)` : "";
  const out = $("test-result");
  if (m.type === "testProgress") {
    out.textContent = `running… ${s ? s.trials : 0} of ${m.trials} trials done` + (s ? `: ${counts}` : "");
    return;
  }
  if (m.type === "test") {
    out.textContent = `${s.successes} of ${s.trials} walked ${limit} s (mean ${s.mean_walk_time_s.toFixed(2)} s)`;
    out.dataset.summary = JSON.stringify(Object.assign({ limit_s: limit }, s));
  } else if (m.type === "testStopped") {
    out.textContent = `stopped after ${s ? s.trials : 0} of ${m.trials} trials` + (s ? `: ${counts}` : "");
  } else if (m.type === "testError") {
    out.textContent = "";
    showError("test task: " + m.message);
  }
  setTesting(null);
}

/** A loaded checkpoint trains on its own model, and a θ file from the CLI comes with one:
 * the controls show it (wasm's `model` JSON), or, if the page has no controls for it
 * (`json` null), the message `unshown` says so. */

// ---------- training, test task ----------
/** The learner's cheapest stretch of episodes so far (core CostWindow), or null. */
function showBest(best) {
  bestStretch = best;
  $("use-best").disabled = !best || training;
  $("best-info").textContent = best
    ? `episodes ${best.last_episode - best.window + 1}–${best.last_episode}: ${best.cost_per_step.toFixed(4)} per step, ${best.mean_steps.toFixed(0)} steps to failure`
    : "";
}

/** The #best-window field: a whole number of episodes, or null after showing why not. */
function bestWindow() {
  const v = Number($("best-window").value);
  if (Number.isInteger(v) && v >= 1 && v <= 1e6) return v;
  showError(`best stretch: enter a whole number of episodes from 1 to 1000000, got ${JSON.stringify($("best-window").value)}`);
  return null;
}

function setTraining(on) {
  training = on;
  $("train-toggle").textContent = on ? "Stop training" : "Start training";
  $("train-toggle").classList.toggle("running", on);
  lockLearnerControls();
}

/** While training, the learner sets θ and keeps its model and hyper-parameters, so the
 * controls of those are off; the slope start is off on the incline, which has none. */
function lockLearnerControls() {
  const ids = ["preset", "posture", "offset-right", "offset-left", "slope-form", "fall-height", "fall-thigh-angle", "learner", "load-theta"];
  for (const id of ids) $(id).disabled = training;
  for (const input of $("sliders").querySelectorAll("input")) input.disabled = training;
  $("slope-start").disabled = training || settings.incline;
  $("use-best").disabled = training || !bestStretch;
  $("sliders").title = training ? "The learner sets θ while it trains: stop training to change θ or the model" : "";
}

function toggleTraining() {
  if (!training) {
    const theta = settings.theta.slice();
    theta[8] = Math.max(theta[8], 0.02); // the learner explores: θ9 above its floor
    const best = bestWindow();
    if (best === null) return;
    if (trainerFresh) { curve = []; $("episodes").textContent = "0"; showBest(null); }
    worker.postMessage({ type: "start", theta, model: modelJson(), seed: 1, learner: JSON.stringify(LEARNERS[settings.learner]), fresh: trainerFresh, bestWindow: best });
    trainerFresh = false;
    setTraining(true);
  } else {
    worker.postMessage({ type: "stop" });
    setTraining(false);
  }
}

function setTesting(run) {
  testing = run;
  $("test").textContent = run ? "Stop test" : "Test task";
  $("test").classList.toggle("running", Boolean(run));
}

/** Starts the test task with the page's θ, model, trials and limit; or stops the one running. */
function toggleTest() {
  if (testing) { worker.postMessage({ type: "stopTest", id: testing.id }); return; }
  const trials = Number($("trials").value), limit = Number($("limit").value);
  if (!(Number.isInteger(trials) && trials >= 1 && trials <= 1000)) { showError(`trials: enter a whole number from 1 to 1000, got ${JSON.stringify($("trials").value)}`); return; }
  if (!(Number.isFinite(limit) && limit > 0 && limit <= 1000)) { showError(`limit: enter a time in seconds above 0 and at most 1000, got ${JSON.stringify($("limit").value)}`); return; }
  clearError();
  setTesting({ id: ++testCount, limit });
  const out = $("test-result");
  out.textContent = "running…";
  delete out.dataset.summary;
  worker.postMessage({ type: "test", id: testing.id, theta: settings.theta, model: modelJson(), trials, limit, seed: 1 });
}
