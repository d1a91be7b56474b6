// The source of the page's workers (Blob URLs of the glue followed by this function): the
// paper's actor-critic, the test task, and the walks of the batch learners.
"use strict";
scriptLoaded("worker");

// ---------- the workers ----------
function workerMain() {
  const TEST_STEPS = 50; // control steps between checks of the clock
  let trainer = null;
  let running = false;
  let ready = null;
  let test = null; // the running test task: {run, id}
  function post(m) { self.postMessage(m); }
  // Runs the test task about 100 ms at a time, so that Stop and training go on between.
  function testLoop(id) {
    if (!test || test.id !== id) return;
    try {
      const t0 = performance.now();
      while (!test.run.done() && performance.now() - t0 < 100) test.run.run(TEST_STEPS);
      const done = test.run.done();
      post({ type: done ? "test" : "testProgress", id, summary: JSON.parse(test.run.summary() ?? "null"), trials: test.trials });
      if (done) { test.run.free(); test = null; return; }
    } catch (e) { test = null; post({ type: "testError", id, message: String(e && e.message || e) }); return; }
    setTimeout(() => testLoop(id), 0);
  }
  function fail(e) { running = false; post({ type: "error", message: String(e && e.message || e) }); }
  function loop() {
    if (!running || !trainer) return;
    try {
      const t0 = performance.now();
      const records = JSON.parse(trainer.runEpisodes(5));
      post({ type: "episodes", records, theta: Array.from(trainer.theta()), episodes: trainer.episodes(), best: JSON.parse(trainer.bestWindow() ?? "null"), ms: performance.now() - t0 });
    } catch (e) { fail(e); return; }
    setTimeout(loop, 0);
  }
  self.onmessage = async (ev) => {
    const m = ev.data;
    try {
      if (m.type === "init") {
        ready = wasm_bindgen({ module_or_path: m.module });
        await ready;
        post({ type: "ready" });
      } else if (m.type === "walk") {
        // One walk of a batch learner (runWalkJob): its outcome, or why it could not run.
        await ready;
        let outcome;
        try { outcome = wasm_bindgen.runWalkJob(m.job); } catch (e) { post({ type: "walkError", run: m.run, message: String(e && e.message || e) }); return; }
        post({ type: "walked", run: m.run, index: m.index, outcome });
      } else if (m.type === "start") {
        await ready;
        if (m.fresh || !trainer) {
          trainer = new wasm_bindgen.Trainer(new Float64Array(m.theta), m.model, m.seed, m.learner);
          trainer.trackBestWindow(m.bestWindow);
        }
        running = true;
        loop();
      } else if (m.type === "stop") {
        running = false;
        post({ type: "stopped" });
      } else if (m.type === "resetCritic") {
        if (trainer) trainer.resetCritic();
      } else if (m.type === "checkpoint") {
        post({ type: "checkpoint", json: trainer ? trainer.checkpoint() : null });
      } else if (m.type === "load") {
        await ready;
        trainer = wasm_bindgen.Trainer.fromCheckpoint(m.json);
        trainer.trackBestWindow(m.bestWindow);
        post({ type: "loaded", theta: Array.from(trainer.theta()), episodes: trainer.episodes(), learner: JSON.parse(m.json).learner, model: trainer.pageModel() ?? null });
      } else if (m.type === "test") {
        await ready;
        if (test) test.run.free();
        test = null;
        try {
          test = { id: m.id, trials: m.trials, run: new wasm_bindgen.TestRun(new Float64Array(m.theta), m.model, m.trials, m.limit, m.seed) };
        } catch (e) { post({ type: "testError", id: m.id, message: String(e && e.message || e) }); return; }
        testLoop(m.id);
      } else if (m.type === "stopTest") {
        if (test && test.id === m.id) {
          post({ type: "testStopped", id: m.id, summary: JSON.parse(test.run.summary() ?? "null"), trials: test.trials });
          test.run.free();
          test = null;
        }
      }
    } catch (e) { fail(e); }
  };
}
