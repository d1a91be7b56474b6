// The pool of walk workers: a batch learner's walks (wasm Learning.walkJob's JSON), one walk
// per message to whichever worker is free, their outcomes gathered in job order. A walk's
// outcome depends on its job alone, so the run is the same with any number of workers.
"use strict";
scriptLoaded("pool");

/** The pool's size by default: navigator.hardwareConcurrency, and at least 2. */
function defaultWorkers() {
  return Math.max(2, navigator.hardwareConcurrency || 2);
}

/** Thrown into a walk run that cancelWalks stopped. */
const CANCELLED = new Error("cancelled");

/** Makes the pool `size` workers strong (a resize drops the old workers). */
function ensurePool(size) {
  if (page.pool.workers.length === size) return;
  cancelWalks();
  for (const w of page.pool.workers) w.terminate();
  page.pool = { workers: [], idle: [], current: null, runs: page.pool.runs };
  for (let i = 0; i < size; i++) {
    const w = newWorker(page.wasmModule);
    w.onmessage = (ev) => onWalked(w, ev.data);
    w.onerror = (e) => showError("walk worker: " + e.message);
    page.pool.workers.push(w);
    page.pool.idle.push(w);
  }
}

/** Runs `jobs` (JSON strings) in the pool; resolves to their outcomes' JSON, in job order. */
function runWalks(jobs) {
  cancelWalks();
  return new Promise((resolve, reject) => {
    const run = { id: ++page.pool.runs, jobs, outcomes: new Array(jobs.length), next: 0, done: 0, resolve, reject };
    if (jobs.length === 0) { resolve([]); return; }
    page.pool.current = run;
    for (const w of page.pool.idle.splice(0)) release(w);
  });
}

/** Gives a free worker the current run's next walk, or keeps it idle. */
function release(w) {
  const run = page.pool.current;
  if (!run || run.next >= run.jobs.length) { page.pool.idle.push(w); return; }
  const index = run.next++;
  w.postMessage({ type: "walk", run: run.id, index, job: run.jobs[index] });
}

function onWalked(w, m) {
  const run = page.pool.current;
  if (run && m.run === run.id) {
    if (m.type === "walkError") {
      page.pool.current = null;
      run.reject(new Error(m.message));
    } else if (m.type === "walked") {
      run.outcomes[m.index] = m.outcome;
      if (++run.done === run.jobs.length) {
        page.pool.current = null;
        run.resolve(run.outcomes);
      }
    }
  }
  release(w); // a walk of a cancelled run: its worker is free again
}

/** Stops feeding the current run (its promise rejects with CANCELLED); walks already out
 * finish, and their outcomes are dropped. */
function cancelWalks() {
  const run = page.pool.current;
  page.pool.current = null;
  if (run) run.reject(CANCELLED);
}
