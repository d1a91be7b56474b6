// The page's shared ground: constants, the state every script reads, the error box, and
// loading the wasm. The page's scripts are classic scripts (so that the page also works
// opened from file://: no ES modules, no fetch); their top-level names are shared, loaded in
// index.html's order: base, settings, view, plots, worker, learning, controls, main.
// The bundle pkg/cpg_biped.js holds the wasm-bindgen glue as source text and the wasm as
// base64.
"use strict";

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

let PRESETS = null;
let LEARNERS = null; // the actor-critic's choices -> hyper-parameters: its presets, and "checkpoint" once one is loaded
let BATCH_LEARNERS = []; // the learners whose walks run in the pool (wasm batchLearners()), the recommended one first
// The shipped walkers (thetas/*.json, inlined by scripts/build-web.sh): file stem -> θ file.
const SHIPPED_WALKERS = typeof CPG_SHIPPED_WALKERS === "object" ? CPG_SHIPPED_WALKERS : {};
let wasmModule = null; // the compiled wasm, which every worker instantiates
let walker = null;
// slopeStart (m of x) and fallHeight (m), set from the core's defaults once the wasm is
// loaded (restoreSettings); fallThighAngle (rad) is null while off, as in docs/model.md §8.
let settings = { theta: [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5, 0.0], u0: 5.5, slope: 0, slopeStart: null, incline: false, anglesFrom: "slope-normal", posture: "taga", legOffsets: [0, 0], fallHeight: null, fallThighAngle: null, rough: 0, preset: "ht", learner: "cma-es" };
let playing = false;
let lastFrame = 0;
let owed = 0;
let trail = [];
let worker = null;
let training = false;
let trainerFresh = true; // the next start creates a learner from the current θ
let testing = null; // the test task running: {id, limit}
let testCount = 0;
let bestStretch = null; // the learner's cheapest stretch of episodes (showBest)
let curve = []; // the actor-critic's episodes: {episode, cost, steps, theta}
let batch = null; // the batch learner's run (learning.js newBatch)
let bestWalk = { walkS: 0, theta: null, episode: 0 }; // the longest walk of the run so far, s, and its θ
let bestCurve = []; // [episode, best walk so far (s)]
let replayWhileLearning = false; // while learning, the walker starts again after a fall
let epsWindow = [];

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
  PRESETS = JSON.parse(wasm_bindgen.presets());
  LEARNERS = JSON.parse(wasm_bindgen.learnerPresets());
  BATCH_LEARNERS = wasm_bindgen.batchLearners();
  wasmModule = module;
  startWorker(module);
  return module;
}
