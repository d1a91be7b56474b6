// The page's shared ground: constants, the page's state (`page`), the error box, and loading
// the wasm. The page's scripts are classic scripts (so that the page also works opened from
// file://: no ES modules, no fetch); their top-level names are shared. They load in the order
// of PAGE_SCRIPTS, which each checks as it loads (scriptLoaded) and main checks whole before
// the page starts.
// The bundle pkg/cpg_biped.js holds the wasm-bindgen glue as source text and the wasm as
// base64.
"use strict";

// The page's scripts (web/js/NAME.js) in the order index.html must load them: base first (the
// state and constants everyone reads), main last (it starts the page, calling them all).
const PAGE_SCRIPTS = ["base", "settings", "view", "plots", "worker", "pool", "learning", "controls", "main"];
const loadedScripts = ["base"];

/** Called first by every script but base: refuses to load out of PAGE_SCRIPTS' order. */
function scriptLoaded(name) {
  const expected = PAGE_SCRIPTS[loadedScripts.length];
  if (name !== expected) {
    throw new Error(`js/${name}.js loaded where js/${expected}.js should be: web/index.html must load ${PAGE_SCRIPTS.map((n) => `js/${n}.js`).join(", ")} in that order`);
  }
  loadedScripts.push(name);
}

const CONTROL_DT = 0.01;
const STORAGE_KEY = "cpg-biped:settings";
const $ = (id) => document.getElementById(id);
const THETA_LABELS = ["θ1", "θ2", "θ3", "θ4", "θ5", "θ6", "θ7", "θ8", "θ9 (variance)"];
const THETA_RANGE = { min: -6, max: 6, step: 0.01 };
const POSTURES = ["taga", "turned", "custom"]; // values of the #posture select
// #slope-form value -> settings.incline, settings.anglesFrom (the core's InclineVertical
// names, as the CLI's --angles-from)
const SLOPE_FORMS = {
  profile: { incline: false, anglesFrom: "slope-normal" },
  incline: { incline: true, anglesFrom: "slope-normal" },
  "incline-gravity": { incline: true, anglesFrom: "gravity" },
};
// #ground values: rough ground's amplitude A, m (the CLI's --terrain rough:A); 0: the slope.
const ROUGH_AMPLITUDES = [0, 0.01, 0.02, 0.03, 0.05];
const ANGLES_FROM = [...new Set(Object.values(SLOPE_FORMS).map((f) => f.anglesFrom))];
/** The #slope-form value of this slope form and reading of its angles, or undefined. */
const slopeFormOf = (incline, anglesFrom) =>
  Object.keys(SLOPE_FORMS).find((k) => SLOPE_FORMS[k].incline === incline && SLOPE_FORMS[k].anglesFrom === anglesFrom);

// The shipped walkers (thetas/*.json, inlined by scripts/build-web.sh): file stem -> θ file.
const SHIPPED_WALKERS = typeof CPG_SHIPPED_WALKERS === "object" ? CPG_SHIPPED_WALKERS : {};

// The page's state: every value the scripts share and change, in one object. The comment
// above each group names the scripts that set its fields; the others only read them.
const page = {
  // base.js (load), from the wasm once it is loaded.
  presets: null, // the paper's θ presets: name -> θ1..θ8
  learners: null, // the actor-critic's choices -> hyper-parameters: its presets, and "checkpoint" once one is loaded (controls.js)
  batchLearners: [], // the learners whose walks run in the pool (wasm batchLearners()), the recommended one first
  wasmModule: null, // the compiled wasm, which every worker instantiates
  // The user's choices, saved in localStorage: settings.js restores them, controls.js sets
  // them from the controls, learning.js sets theta (and preset, learner) as a learner runs.
  // slopeStart (m of x) and fallHeight (m) come from the core's defaults once the wasm is
  // loaded (restoreSettings); fallThighAngle (rad) is null while off, as in docs/model.md §8.
  settings: { theta: [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5, 0.0], u0: 5.5, slope: 0, slopeStart: null, incline: false, anglesFrom: "slope-normal", posture: "taga", legOffsets: [0, 0], fallHeight: null, fallThighAngle: null, rough: 0, preset: "ht", learner: "cma-es" },
  // view.js: the walker on the canvas and its animation.
  walker: null, // the wasm Walker
  playing: false,
  lastFrame: 0, // the last frame's time, ms
  owed: 0, // model time owed to the clock, s
  trail: [], // the hip's recent positions
  // learning.js: the learners, the test task and their worker (controls.js sets trainerFresh
  // when θ or the model changes under a learner).
  workerUrl: null, // the Blob URL of the workers' source (the glue and workerMain)
  worker: null, // the worker of the paper's actor-critic and of the test task
  training: false,
  trainerFresh: true, // the next start creates a learner from the current θ
  replayWhileLearning: false, // while learning, the walker starts again after a fall
  testing: null, // the test task running: {id, limit}
  testCount: 0, // test tasks started, for their ids
  bestStretch: null, // the learner's cheapest stretch of episodes (showBest)
  curve: [], // the actor-critic's episodes: {episode, cost, steps, theta}
  batch: null, // the batch learner's run (newBatch)
  bestWalk: { walkS: 0, theta: null, episode: 0 }, // the longest walk of the run so far, s, and its θ
  bestCurve: [], // [episode, best walk so far (s)]
  epsWindow: [], // recent {t, episodes}, for the episodes per second
  // pool.js: the walk workers. workers: all of them; idle: those without a walk; current: the
  // run being fed, or null.
  pool: { workers: [], idle: [], current: null, runs: 0 },
};

function showError(message) {
  const box = $("error");
  box.textContent = message;
  box.hidden = false;
  clearTimeout(showError.timer);
  showError.timer = setTimeout(() => { box.hidden = true; }, 8000);
}

function clearError() { $("error").hidden = true; }

// ---------- loading the wasm ----------
function decodeBase64(b64) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return bytes;
}

async function load() {
  (0, eval)(CPG_GLUE_SRC + "\n;globalThis.wasm_bindgen = wasm_bindgen;"); // the glue's `let` stays local to eval
  const module = await WebAssembly.compile(decodeBase64(CPG_WASM_BASE64));
  await wasm_bindgen({ module_or_path: module });
  page.presets = JSON.parse(wasm_bindgen.presets());
  page.learners = JSON.parse(wasm_bindgen.learnerPresets());
  page.batchLearners = wasm_bindgen.batchLearners();
  page.wasmModule = module;
  startWorker(module);
  return module;
}
