// Learning and the test task: the actor-critic's worker, the pool of workers that runs a
// batch learner's walks, and the messages they send back.
"use strict";
scriptLoaded("learning");


/** A new worker running workerMain with the wasm `module`. */
function newWorker(module) {
  if (!page.workerUrl) {
    const src = CPG_GLUE_SRC + "\n;(" + workerMain.toString() + ")();\n";
    page.workerUrl = URL.createObjectURL(new Blob([src], { type: "text/javascript" }));
  }
  const w = new Worker(page.workerUrl);
  w.postMessage({ type: "init", module });
  return w;
}

/** The worker of the paper's actor-critic and of the test task. */
function startWorker(module) {
  page.worker = newWorker(module);
  page.worker.onmessage = onWorkerMessage;
  page.worker.onerror = (e) => showError("training worker: " + e.message);
}

function onWorkerMessage(ev) {
  const m = ev.data;
  if (m.type === "episodes") {
    for (const r of m.records) {
      page.curve.push({ episode: r.episode, cost: r.mean_cost, steps: r.steps, theta: r.theta });
      const walkS = r.steps * CONTROL_DT;
      if (walkS > page.bestWalk.walkS) {
        page.bestWalk = { walkS, theta: r.theta, episode: r.episode };
        page.bestCurve.push([r.episode, walkS]); // a step curve: a point where it rises
      }
    }
    $("best-walk").textContent = page.bestWalk.walkS.toFixed(2);
    if (page.training) $("learn-status").textContent = `episode ${m.episodes} · best walk ${page.bestWalk.walkS.toFixed(1)} s`;
    if (page.curve.length > 20000) page.curve = page.curve.filter((_, i) => i % 2 === 0);
    $("episodes").textContent = String(m.episodes);
    const now = performance.now();
    page.epsWindow.push({ t: now, n: m.records.length });
    page.epsWindow = page.epsWindow.filter((e) => now - e.t < 3000);
    const span = Math.max(250, now - page.epsWindow[0].t);
    const n = page.epsWindow.reduce((a, e) => a + e.n, 0);
    $("eps-rate").textContent = (1000 * n / span).toFixed(0);
    // Episodes finished after a stop still reach the curves; their θ does not overwrite a θ
    // or model the user chose since (trainerFresh).
    if (page.training || !page.trainerFresh) applyTheta(m.theta, { fromTrainer: true });
    showBest(m.best);
    drawCurves();
  } else if (m.type.startsWith("test")) {
    onTestMessage(m);
  } else if (m.type === "checkpoint") {
    if (!m.json) { showError("no learner yet: start training first"); return; }
    download("cpg-biped-checkpoint.json", m.json);
  } else if (m.type === "loaded") {
    page.trainerFresh = false;
    dropBatch();
    clearCurves();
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
  if (!page.testing || m.id !== page.testing.id) return;
  const s = m.summary, limit = page.testing.limit;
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


// ---------- training, test task ----------
/** The learner's cheapest stretch of episodes so far (core CostWindow), or null. */
function showBest(best) {
  page.bestStretch = best;
  $("use-best").disabled = !(best || page.batch) || page.training;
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
  page.training = on;
  page.replayWhileLearning = on;
  $("train-toggle").textContent = on ? "Stop training" : "Start training";
  $("train-toggle").classList.toggle("running", on);
  lockLearnerControls();
}

/** While training, the learner sets θ and keeps its model and hyper-parameters, so the
 * controls of those are off; the slope start is off on the incline, which has none. */
function lockLearnerControls() {
  const ids = ["preset", "posture", "offset-right", "offset-left", "slope-form", "fall-height", "fall-thigh-angle", "learner", "load-theta"];
  for (const id of ids) $(id).disabled = page.training;
  for (const input of $("sliders").querySelectorAll("input")) input.disabled = page.training;
  $("slope-start").disabled = page.training || page.settings.incline || page.settings.rough > 0;
  $("ground").disabled = page.training;
  // Rough ground replaces the slope.
  $("slope").disabled = page.training || page.settings.rough > 0;
  $("slope-form").disabled = page.training || page.settings.rough > 0;
  $("use-best").disabled = page.training || !(page.bestStretch || page.batch);
  for (const id of ["seed", "workers"]) $(id).disabled = page.training;
  $("sliders").title = page.training ? "The learner sets θ while it trains: stop training to change θ or the model" : "";
}

/** Whether `name` is a batch learner's (its walks run in the pool). */
const isBatch = (name) => page.batchLearners.includes(name);

/** Starts the chosen learner (a new one if trainerFresh, else the one so far), or stops it. */
function toggleTraining() {
  if (isBatch(page.settings.learner)) { toggleBatch(); return; }
  if (!page.training) {
    const theta = page.settings.theta.slice();
    theta[8] = Math.max(theta[8], 0.02); // the learner explores: θ9 above its floor
    const best = bestWindow(), seed = seedValue();
    if (best === null || seed === null) return;
    if (page.trainerFresh) { clearCurves(); dropBatch(); showBest(null); }
    page.worker.postMessage({ type: "start", theta, model: modelJson(), seed, learner: JSON.stringify(page.learners[page.settings.learner]), fresh: page.trainerFresh, bestWindow: best });
    page.trainerFresh = false;
    setTraining(true);
    $("learn-status").textContent = "the paper's actor-critic is learning…";
  } else {
    page.worker.postMessage({ type: "stop" });
    setTraining(false);
    $("learn-status").textContent = `stopped after ${$("episodes").textContent} episodes · best walk ${page.bestWalk.walkS.toFixed(1)} s`;
  }
}

/** The #seed field: a whole number from 0 to 2^32 − 1, or null after showing why not. */
function seedValue() {
  const v = Number($("seed").value);
  if (Number.isInteger(v) && v >= 0 && v <= 0xffffffff) return v;
  showError(`seed: enter a whole number from 0 to 4294967295, got ${JSON.stringify($("seed").value)}`);
  return null;
}

/** The #workers field: a whole number of walk workers from 1 to 64, or null after showing why not. */
function workersValue() {
  const v = Number($("workers").value);
  if (Number.isInteger(v) && v >= 1 && v <= 64) return v;
  showError(`workers: enter a whole number from 1 to 64, got ${JSON.stringify($("workers").value)}`);
  return null;
}

/** Forgets the curves and the best walk of the run so far. */
function clearCurves() {
  page.curve = [];
  page.bestCurve = [];
  page.bestWalk = { walkS: 0, theta: null, episode: 0 };
  $("episodes").textContent = "0";
  $("best-walk").textContent = "0";
  drawCurves();
}

// ---------- batch learners (CMA-ES, the natural actor-critic) ----------
// The learner (a wasm Learning) lives here on the main thread. Each iteration it asks for
// walks, the pool runs them in its workers, and their outcomes go back in job order, so a
// seed gives `cpg-biped train --learner NAME --seed N`'s run whatever the pool's size.

/** Drops the batch learner's run, if any. */
function dropBatch() {
  if (!page.batch) return;
  page.batch.running = false;
  cancelWalks();
  page.batch.learning.free();
  page.batch = null;
}

/** A run of `learning` (fresh or from a checkpoint), not started. */
function newBatch(learning) {
  dropBatch();
  page.batch = { learning, running: false, generation: 0, checking: false, wallMs: 0, startedAt: 0, rows: [] };
}

function toggleBatch() {
  if (page.training) {
    page.batch.running = false;
    page.batch.wallMs += performance.now() - page.batch.startedAt;
    cancelWalks(); // the walks out are asked for again on the next start
    setTraining(false);
    showBatchStatus("stopped");
    return;
  }
  const seed = seedValue(), workers = workersValue();
  if (seed === null || workers === null) return;
  if (page.trainerFresh || !page.batch || page.batch.learning.name() !== page.settings.learner) {
    let learning;
    try {
      learning = new wasm_bindgen.Learning(page.settings.learner, new Float64Array(page.settings.theta), modelJson(), seed);
    } catch (e) { showError("learner: " + (e.message || e)); return; }
    clearCurves();
    showBest(null);
    newBatch(learning);
  }
  clearError();
  ensurePool(workers);
  page.trainerFresh = false;
  page.batch.running = true;
  page.batch.startedAt = performance.now();
  page.epsWindow = [{ t: page.batch.startedAt, episodes: page.batch.learning.episodes() }];
  setTraining(true);
  batchLoop(page.batch);
}

/** Runs `b`'s iterations until it is stopped, fails or has passed its check. */
async function batchLoop(b) {
  try {
    while (b.running && !b.learning.finished()) {
      const n = b.learning.askWalks();
      const jobs = Array.from({ length: n }, (_, i) => b.learning.walkJob(i));
      showBatchStatus();
      const outcomes = await runWalks(jobs);
      if (page.batch !== b) return;
      const row = b.learning.tellWalks("[" + outcomes.join(",") + "]");
      b.checking = row === undefined;
      if (row !== undefined) onBatchRow(b, JSON.parse(row));
    }
  } catch (e) {
    if (e === CANCELLED || page.batch !== b) return;
    showError("learning: " + (e.message || e));
    b.running = false;
    setTraining(false);
    return;
  }
  if (b.running && b.learning.finished()) onBatchFinished(b);
}

/** An iteration's record: the curves, the counters, and the walker when it found a better θ. */
function onBatchRow(b, r) {
  b.generation = r.iteration;
  // The best walker: the iteration's best candidate, or the mean whose check it passed.
  let walkS = r.best_walk_s, theta = r.best_theta;
  if (r.check && r.check[0] === r.check[1] && r.check_mean_walk_s > walkS) { walkS = r.check_mean_walk_s; theta = r.theta; }
  const better = theta && walkS > page.bestWalk.walkS;
  if (better) page.bestWalk = { walkS, theta, episode: r.episode };
  b.rows.push({ iteration: r.iteration, episode: r.episode, best: r.best_walk_s, mean: r.mean_walk_s, stepSize: r.step_size, theta: r.theta });
  page.bestCurve.push([r.episode, page.bestWalk.walkS]);
  if (b.rows.length > 20000) b.rows = b.rows.filter((_, i) => i % 2 === 0);
  $("episodes").textContent = String(r.episode);
  $("best-walk").textContent = page.bestWalk.walkS.toFixed(2);
  updateRate(r.episode);
  drawCurves();
  showBatchStatus();
  if (better) showBestWalker();
}

/** Episodes per second over the last 3 s or so of a batch run (since its start at first). */
function updateRate(episodes) {
  const now = performance.now();
  page.epsWindow.push({ t: now, episodes });
  // The oldest point kept is the last one at least 3 s back, so that a generation slower
  // than 3 s still has a rate.
  while (page.epsWindow.length > 2 && now - page.epsWindow[1].t >= 3000) page.epsWindow.shift();
  const first = page.epsWindow[0], span = now - first.t;
  $("eps-rate").textContent = span > 0 ? (1000 * (episodes - first.episodes) / span).toFixed(0) : "0";
}

/** The canvas starts again from the initial posture with the best θ so far. */
function showBestWalker() {
  applyTheta(page.bestWalk.theta, { fromTrainer: true });
  resetWalker();
  setPlaying(true);
}

function onBatchFinished(b) {
  b.running = false;
  b.wallMs += performance.now() - b.startedAt;
  setTraining(false);
  useRecommended();
  showBatchStatus("done");
}

/** The batch learner's recommended θ into the sliders, and the walker starts again with it. */
function useRecommended() {
  applyTheta(Array.from(page.batch.learning.recommended()), { fromTrainer: true });
  resetWalker();
  $("use-best").disabled = page.training;
}

/** The status line: "generation 12 · best walk 8.4 s · 640 episodes", what the learner does
 * now, and once done how it chose its θ. */
function showBatchStatus(state) {
  if (!page.batch) return;
  const b = page.batch, l = b.learning;
  const counts = `generation ${b.generation} · best walk ${page.bestWalk.walkS.toFixed(1)} s · ${l.episodes()} episodes`;
  let text;
  if (state === "done") text = `done in ${(b.wallMs / 1000).toFixed(1)} s: ${l.selectedBy()} · ${counts}`;
  else if (state === "stopped" || !b.running) text = `stopped · ${counts}`;
  else if (b.checking) text = `${counts} · checking the mean θ on fresh walks`;
  else text = counts;
  $("learn-status").textContent = text;
}

/** "Learn to walk": the recommended learner from zero feedback on the page's terrain. */
function learnToWalk() {
  if (page.training) toggleTraining();
  page.settings.theta = page.presets.zero.concat([page.settings.theta[8]]);
  page.settings.preset = "zero";
  page.settings.learner = page.batchLearners[0];
  syncSliders();
  persist();
  page.trainerFresh = true;
  resetWalker();
  toggleTraining();
}

function setTesting(run) {
  page.testing = run;
  $("test").textContent = run ? "Stop test" : "Test task";
  $("test").classList.toggle("running", Boolean(run));
}

/** Starts the test task with the page's θ, model, trials and limit; or stops the one running. */
function toggleTest() {
  if (page.testing) { page.worker.postMessage({ type: "stopTest", id: page.testing.id }); return; }
  const trials = Number($("trials").value), limit = Number($("limit").value);
  if (!(Number.isInteger(trials) && trials >= 1 && trials <= 1000)) { showError(`trials: enter a whole number from 1 to 1000, got ${JSON.stringify($("trials").value)}`); return; }
  if (!(Number.isFinite(limit) && limit > 0 && limit <= 1000)) { showError(`limit: enter a time in seconds above 0 and at most 1000, got ${JSON.stringify($("limit").value)}`); return; }
  clearError();
  setTesting({ id: ++page.testCount, limit });
  const out = $("test-result");
  out.textContent = "running…";
  delete out.dataset.summary;
  page.worker.postMessage({ type: "test", id: page.testing.id, theta: page.settings.theta, model: modelJson(), trials, limit, seed: 1 });
}
