// cpg-biped page: animation on the main thread, training in a Blob-URL classic worker.
// Classic scripts only, so the page also works opened from file:// (no ES modules, no
// fetch): the bundle pkg/cpg_biped.js holds the wasm-bindgen glue as source text and the
// wasm as base64.
"use strict";

(function () {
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
  const ANGLES_FROM = [...new Set(Object.values(SLOPE_FORMS).map((f) => f.anglesFrom))];
  /** The #slope-form value of this slope form and reading of its angles, or undefined. */
  const slopeFormOf = (incline, anglesFrom) =>
    Object.keys(SLOPE_FORMS).find((k) => SLOPE_FORMS[k].incline === incline && SLOPE_FORMS[k].anglesFrom === anglesFrom);

  let PRESETS = null;
  let LEARNERS = null; // learner choice -> hyper-parameters: the presets, and "checkpoint" once one is loaded
  let walker = null;
  // slopeStart (m of x) and fallHeight (m), set from the core's defaults once the wasm is
  // loaded (restoreSettings); fallThighAngle (rad) is null while off, as in docs/model.md §8.
  let settings = { theta: [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5, 0.0], u0: 5.5, slope: 0, slopeStart: null, incline: false, anglesFrom: "slope-normal", posture: "taga", legOffsets: [0, 0], fallHeight: null, fallThighAngle: null, preset: "ht", learner: "default" };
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
  let curve = []; // {episode, cost, steps, theta}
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
    startWorker(module);
    return module;
  }

  // ---------- the training worker ----------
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
  function showModel(json, unshown) {
    if (json === null) {
      showError(unshown);
      return;
    }
    const model = JSON.parse(json);
    Object.assign(settings, { u0: model.u0, slope: model.slope_deg, incline: model.incline, anglesFrom: model.angles_from, fallHeight: model.fall_height, fallThighAngle: model.fall_thigh_angle });
    // Level ground and the incline have no slope start: the page keeps its own.
    if (model.slope_start !== null && model.slope_deg !== 0) settings.slopeStart = model.slope_start;
    const calibrated = Array.from(wasm_bindgen.calibratedLegOffsets());
    settings.posture = model.leg_offsets.every((v) => v === 0) ? "taga" : model.leg_offsets.every((v, i) => v === calibrated[i]) ? "turned" : "custom";
    if (settings.posture === "custom") settings.legOffsets = model.leg_offsets.slice();
  }

  // ---------- settings, sliders, persistence ----------
  /** Shows a loaded checkpoint's hyper-parameters in the learner choice: its preset, or "checkpoint". */
  function showLearner(params) {
    const same = (a) => Object.keys(a).length === Object.keys(params).length && Object.keys(a).every((k) => a[k] === params[k]);
    let name = Object.keys(LEARNERS).find((n) => same(LEARNERS[n]));
    if (!name) {
      name = "checkpoint";
      let option = $("learner").querySelector('option[value="checkpoint"]');
      if (!option) $("learner").append(option = Object.assign(document.createElement("option"), { value: name, textContent: "the checkpoint's" }));
      option.title = JSON.stringify(params);
      LEARNERS[name] = params;
    }
    settings.learner = name;
    $("learner").value = name;
    persist();
  }

  function buildLearnerChoice() {
    for (const [name, params] of Object.entries(LEARNERS)) {
      const option = document.createElement("option");
      Object.assign(option, { value: name, textContent: name, title: JSON.stringify(params) });
      $("learner").append(option);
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
    settings.theta.forEach((v, i) => setSlider("theta-" + (i + 1), v));
    setSlider("u0", settings.u0);
    setSlider("slope", settings.slope);
    $("preset").value = settings.preset;
    $("posture").value = settings.posture;
    $("custom-offsets").hidden = settings.posture !== "custom";
    $("offset-right").value = String(settings.legOffsets[0]); // a checkpoint's: the shortest exact decimals
    $("offset-left").value = String(settings.legOffsets[1]);
    $("slope-form").value = slopeFormOf(settings.incline, settings.anglesFrom);
    $("slope-start").value = String(settings.slopeStart);
    $("fall-height").value = String(settings.fallHeight);
    $("fall-thigh-angle").value = settings.fallThighAngle === null ? "" : String(settings.fallThighAngle);
    lockLearnerControls();
    $("learner").value = settings.learner;
  }

  function setSlider(id, v) {
    $(id).value = String(v);
    $(id + "-value").textContent = Number(v).toFixed(id === "theta-9" ? 3 : 2);
  }

  function onSliderInput(id, v) {
    if (id === "u0") settings.u0 = v;
    else if (id === "slope") settings.slope = v;
    else settings.theta[Number(id.split("-")[1]) - 1] = v;
    if (id !== "slope" && id !== "u0") settings.preset = "custom";
    setSlider(id, v);
    $("preset").value = settings.preset;
    trainerFresh = true;
    if (id === "u0" || id === "slope") resetWalker(); else walker.setTheta(new Float64Array(settings.theta));
    persist();
  }

  function applyTheta(theta, { fromTrainer = false } = {}) {
    settings.theta = theta.slice(0, 9);
    settings.preset = "custom";
    syncSliders();
    if (walker) walker.setTheta(new Float64Array(settings.theta));
    if (!fromTrainer) trainerFresh = true;
    persist();
  }

  function persist() {
    try { localStorage.setItem(STORAGE_KEY, JSON.stringify(settings)); } catch (e) { /* storage may be off */ }
  }

  function validSettings(s) {
    return s && Array.isArray(s.theta) && s.theta.length === 9 && s.theta.every(Number.isFinite) && s.theta[8] >= 0
      && Number.isFinite(s.u0) && Number.isFinite(s.slope) && Math.abs(s.slope) <= 6 && Number.isFinite(s.slopeStart)
      && typeof s.incline === "boolean" && anglesFromError(s.incline, s.anglesFrom) === null && POSTURES.includes(s.posture)
      && legOffsetsError(s.legOffsets) === null && fallHeightError(s.fallHeight) === null
      && fallThighAngleError(s.fallThighAngle) === null;
  }

  /** Why this thigh limit (rad, or null for none) is not valid, or null. */
  function fallThighAngleError(angle, name = "thigh limit") {
    return angle === null || (Number.isFinite(angle) && angle > 0) ? null : `${name} must be a number of rad above 0, or none, got ${JSON.stringify(angle)}`;
  }

  /** Why this fall height (m) is not valid, or null; `name` names it in the message. */
  function fallHeightError(height, name = "fall height") {
    return Number.isFinite(height) && height > 0 ? null : `${name} must be a number of metres above 0, got ${JSON.stringify(height)}`;
  }

  /** Why these custom leg offsets (right, left; rad) are not valid, or null. */
  function legOffsetsError(offsets) {
    const max = wasm_bindgen.maxLegOffset();
    if (!Array.isArray(offsets) || offsets.length !== 2) return `leg_offsets must be two numbers (right, left; rad), got ${JSON.stringify(offsets)}`;
    for (const [i, leg] of [[0, "right"], [1, "left"]]) {
      if (!Number.isFinite(offsets[i]) || Math.abs(offsets[i]) > max) return `${leg} leg offset must be a number of rad within ±${max}, got ${JSON.stringify(offsets[i])}`;
    }
    return null;
  }

  /** Why this incline and reading of its angles cannot go together, or null. */
  function anglesFromError(incline, anglesFrom) {
    if (!ANGLES_FROM.includes(anglesFrom)) return `angles_from must be one of ${ANGLES_FROM.join(", ")}, got ${JSON.stringify(anglesFrom)}`;
    if (slopeFormOf(incline, anglesFrom) === undefined) return `angles_from ${JSON.stringify(anglesFrom)} needs incline true`;
    return null;
  }

  function restoreSettings() {
    const defaultSlopeStart = wasm_bindgen.defaultSlopeStart(), defaultFallHeight = wasm_bindgen.defaultFallHeight();
    settings.slopeStart = defaultSlopeStart;
    settings.fallHeight = defaultFallHeight;
    const hash = new URLSearchParams(location.hash.slice(1));
    if (hash.has("theta")) {
      const incline = { 0: false, 1: true }[hash.get("incline") ?? 0], anglesFrom = hash.get("angles_from") ?? "slope-normal";
      const slopeStart = hash.has("slope_start") ? Number(hash.get("slope_start")) : defaultSlopeStart;
      const legOffsets = hash.has("leg_offsets") ? hash.get("leg_offsets").split(",").map(Number) : [0, 0];
      const fallHeight = hash.has("fall_height") ? Number(hash.get("fall_height")) : defaultFallHeight;
      const fallThighAngle = hash.has("fall_thigh_angle") ? Number(hash.get("fall_thigh_angle")) : null;
      const s = { theta: hash.get("theta").split(",").map(Number), u0: Number(hash.get("u0") ?? 5.5), slope: Number(hash.get("slope") ?? 0), slopeStart, incline, anglesFrom, posture: hash.get("posture") ?? "taga", legOffsets, fallHeight, fallThighAngle, preset: "custom", learner: "default" };
      if (s.theta.length === 8) s.theta.push(0);
      if (validSettings(s)) { settings = s; return; }
      showError("the link's θ, u0, slope, slope_start, incline, angles_from, posture, leg_offsets, fall_height or fall_thigh_angle is not valid; using the defaults");
    }
    try {
      const s = JSON.parse(localStorage.getItem(STORAGE_KEY) || "null");
      if (s && s.slopeStart === undefined) s.slopeStart = defaultSlopeStart; // saved before the slope-start choice
      if (s && s.posture === undefined) s.posture = "taga"; // saved before the posture choice
      if (s && s.legOffsets === undefined) s.legOffsets = [0, 0]; // saved before custom offsets
      if (s && s.incline === undefined) s.incline = false; // saved before the slope-form choice
      if (s && s.anglesFrom === undefined) s.anglesFrom = "slope-normal"; // saved before the angles-from choice
      if (s && s.fallHeight === undefined) s.fallHeight = defaultFallHeight; // saved before the fall-height choice
      if (s && s.fallThighAngle === undefined) s.fallThighAngle = null; // saved before the thigh limit
      if (validSettings(s)) settings = Object.assign({ preset: "custom" }, s);
      if (!(settings.learner in LEARNERS)) settings.learner = "default"; // saved before the learner choice
    } catch (e) { /* ignore a corrupt entry */ }
  }

  // ---------- the walker ----------
  /** Leg offsets (right, left; rad) of the chosen initial posture: docs/model.md's, turned as
   * calibrated in docs/results.md §2.2 (the values come from the core), or the custom ones. */
  function legOffsets() {
    if (settings.posture === "turned") return wasm_bindgen.calibratedLegOffsets();
    return settings.posture === "custom" ? Float64Array.from(settings.legOffsets) : new Float64Array(2);
  }

  /** The model choices for the walker, the learner and the test task (wasm's `model` JSON). */
  function modelJson() {
    return JSON.stringify({ u0: settings.u0, slope_deg: settings.slope, slope_start: settings.incline ? null : settings.slopeStart, incline: settings.incline, angles_from: settings.anglesFrom, leg_offsets: Array.from(legOffsets()), fall_height: settings.fallHeight, fall_thigh_angle: settings.fallThighAngle });
  }

  function resetWalker() {
    const seed = ($("perturb").checked ? (Date.now() % 100000) : 0) >>> 0;
    try {
      walker = new wasm_bindgen.Walker(new Float64Array(settings.theta), modelJson(), seed, $("perturb").checked);
    } catch (e) { showError(String(e.message || e)); return; }
    trail = [];
    owed = 0;
    updateReadouts();
    draw();
  }

  function stepWalker(n) {
    if (walker.fallen()) return;
    try { walker.step(n); } catch (e) { showError(String(e.message || e)); setPlaying(false); return; }
    const t = walker.time();
    if (trail.length === 0 || t - trail[trail.length - 1].t >= 0.1 - 1e-9) {
      trail.push({ t, joints: Array.from(walker.joints()) });
      if (trail.length > 40) trail.shift();
    }
  }

  function updateReadouts() {
    $("time").textContent = walker.time().toFixed(2);
    $("distance").textContent = walker.joints()[0].toFixed(2);
    const fallen = walker.fallen();
    $("status").textContent = fallen ? `fell at t = ${walker.fallTime().toFixed(2)} s, ${walker.fallCause()}` : (playing ? "walking" : "paused");
    $("status").dataset.fallen = fallen ? "1" : "0";
  }

  function setPlaying(on) {
    playing = on;
    $("play").textContent = on ? "Pause" : "Play";
    $("play").classList.toggle("playing", on);
    lastFrame = performance.now();
    owed = 0;
    updateReadouts();
  }

  function frame(now) {
    if (playing && walker) {
      const speed = $("speed").value;
      if (speed === "max") {
        const until = performance.now() + 12;
        while (performance.now() < until && !walker.fallen()) stepWalker(5);
      } else {
        owed += Math.min(0.25, (now - lastFrame) / 1000) * Number(speed) / CONTROL_DT;
        const n = Math.floor(owed);
        owed -= n;
        for (let i = 0; i < n && !walker.fallen(); i++) stepWalker(1);
      }
      if (walker.fallen()) setPlaying(false);
      updateReadouts();
      draw();
    }
    lastFrame = now;
    requestAnimationFrame(frame);
  }

  // ---------- drawing ----------
  // The camera follows the ground under the hip. On an incline (gravity tilted in the model
  // frame) the whole scene is turned by the slope angle, so that gravity points down.
  function draw() {
    const c = $("scene");
    const ctx = c.getContext("2d");
    const W = c.width, H = c.height;
    const scale = 170; // px per m
    const j = walker.joints();
    const [sin, cos] = walker.gravityDirection();
    const turn = (x, y) => [x * cos - y * sin, x * sin + y * cos];
    const [camX, camY] = turn(j[0], walker.terrainHeight(j[0]));
    const groundY = H - 50;
    const P = (x, y) => { const [X, Y] = turn(x, y); return [W * 0.45 + (X - camX) * scale, groundY - (Y - camY) * scale]; };
    ctx.clearRect(0, 0, W, H);
    ctx.fillStyle = "#eef3fb"; // sky
    ctx.fillRect(0, 0, W, H);
    // ground
    const x0 = Math.floor(j[0] - W / scale), x1 = Math.ceil(j[0] + W / scale);
    const ground = [];
    for (let x = x0; x <= x1 + 1e-9; x += 0.1) ground.push(P(x, walker.terrainHeight(x)));
    ctx.beginPath();
    ctx.moveTo(ground[0][0], H + W);
    for (const [px, py] of ground) ctx.lineTo(px, py);
    ctx.lineTo(ground[ground.length - 1][0], H + W);
    ctx.closePath();
    ctx.fillStyle = "#d9cdb4";
    ctx.fill();
    ctx.strokeStyle = "#8a7a5a";
    ctx.lineWidth = 2;
    ctx.beginPath();
    ground.forEach(([px, py], i) => (i ? ctx.lineTo(px, py) : ctx.moveTo(px, py)));
    ctx.stroke();
    // metre ticks along the ground
    ctx.strokeStyle = "#6b768c";
    ctx.fillStyle = "#6b768c";
    ctx.lineWidth = 1;
    ctx.font = "12px sans-serif";
    for (let x = x0; x <= x1; x++) {
      const [px, py] = P(x, walker.terrainHeight(x));
      ctx.beginPath(); ctx.moveTo(px, py); ctx.lineTo(px, py + 8); ctx.stroke();
      ctx.fillText(x + " m", px + 3, py + 20);
    }
    // stick-figure trail (paper Fig. 7, 9)
    trail.forEach((s, k) => {
      ctx.globalAlpha = 0.08 + 0.25 * (k / trail.length);
      drawFigure(ctx, s.joints, P, "#50607a", 1.5, false);
    });
    ctx.globalAlpha = 1;
    drawFigure(ctx, j, P, null, 5, true);
    // contact marks
    const contacts = walker.contacts();
    [[j[6], j[7]], [j[8], j[9]]].forEach(([x, y], k) => {
      if (contacts[k]) {
        const [px, py] = P(x, y);
        ctx.fillStyle = k === 0 ? "#d6452f" : "#2767d6";
        ctx.beginPath(); ctx.arc(px, py, 6, 0, 2 * Math.PI); ctx.fill();
      }
    });
    ctx.fillStyle = "#1d2330";
    ctx.font = "14px sans-serif";
    const form = sin !== 0 ? (settings.anglesFrom === "gravity" ? " (tilted gravity, angles from gravity)" : " (tilted gravity)")
      : settings.slope !== 0 ? ` from x = ${settings.slopeStart} m` : "";
    ctx.fillText(`t = ${walker.time().toFixed(2)} s   x = ${j[0].toFixed(2)} m   slope ${settings.slope}°${form}`, 12, 20);
    if (walker.fallen()) {
      ctx.fillStyle = "#8a1c1c";
      ctx.font = "bold 22px sans-serif";
      ctx.fillText("fell", W / 2 - 20, 60);
    }
  }

  /** A stick figure from the 10 joint coordinates (model frame); P maps them to the canvas. */
  function drawFigure(ctx, j, P, color, width, detailed) {
    const seg = (a, b, col) => {
      ctx.strokeStyle = color || col;
      ctx.lineWidth = width;
      ctx.lineCap = "round";
      ctx.beginPath(); ctx.moveTo(...P(j[2 * a], j[2 * a + 1])); ctx.lineTo(...P(j[2 * b], j[2 * b + 1])); ctx.stroke();
    };
    // left leg behind, right leg in front
    seg(0, 2, "#7aa0e0"); seg(2, 4, "#7aa0e0");
    seg(0, 1, "#d6452f"); seg(1, 3, "#d6452f");
    if (detailed) {
      ctx.fillStyle = "#1d2330";
      ctx.beginPath(); ctx.arc(...P(j[0], j[1]), 11, 0, 2 * Math.PI); ctx.fill();
    }
  }

  function drawCurves() {
    const block = Math.max(1, Math.floor(curve.length / 300));
    const pts = [];
    for (let i = 0; i < curve.length; i += block) {
      const c = curve.slice(i, i + block);
      pts.push({
        e: c[c.length - 1].episode,
        cost: c.reduce((a, r) => a + r.cost, 0) / c.length,
        steps: c.reduce((a, r) => a + r.steps, 0) / c.length,
        theta: c[c.length - 1].theta,
      });
    }
    plot($("curve-cost"), "cost per step", [pts.map((p) => [p.e, p.cost])]);
    plot($("curve-steps"), "steps until failure", [pts.map((p) => [p.e, p.steps])]);
    plot($("curve-theta"), "θ", Array.from({ length: 9 }, (_, k) => pts.map((p) => [p.e, p.theta[k]])));
  }

  const COLORS = ["#d6452f", "#2767d6", "#2b9a48", "#9b4bc4", "#e08a1e", "#1aa3a3", "#7a5230", "#c43d83", "#555"];
  function plot(canvas, title, series) {
    const ctx = canvas.getContext("2d");
    const W = canvas.width, H = canvas.height, L = 46, B = 18, T = 16;
    ctx.clearRect(0, 0, W, H);
    const all = series.flat();
    ctx.fillStyle = "#1d2330";
    ctx.font = "12px sans-serif";
    ctx.fillText(title, L, 12);
    if (all.length < 1) return;
    let [xmin, xmax] = [all[0][0], all[0][0]], [ymin, ymax] = [all[0][1], all[0][1]];
    for (const [x, y] of all) { xmin = Math.min(xmin, x); xmax = Math.max(xmax, x); ymin = Math.min(ymin, y); ymax = Math.max(ymax, y); }
    if (xmax === xmin) xmax = xmin + 1;
    if (ymax === ymin) { ymax += 0.5; ymin -= 0.5; }
    const px = (x) => L + (x - xmin) / (xmax - xmin) * (W - L - 8);
    const py = (y) => H - B - (y - ymin) / (ymax - ymin) * (H - B - T);
    ctx.strokeStyle = "#aab3c5"; ctx.lineWidth = 1;
    ctx.strokeRect(L, T, W - L - 8, H - B - T);
    ctx.fillStyle = "#5c667a";
    ctx.fillText(ymax.toPrecision(3), 2, T + 10);
    ctx.fillText(ymin.toPrecision(3), 2, H - B);
    ctx.fillText(String(xmax), W - 60, H - 4);
    series.forEach((s, k) => {
      ctx.strokeStyle = COLORS[k % COLORS.length]; ctx.lineWidth = 1.5;
      ctx.beginPath();
      s.forEach(([x, y], i) => (i ? ctx.lineTo(px(x), py(y)) : ctx.moveTo(px(x), py(y))));
      ctx.stroke();
    });
  }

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
    let t = json && (json.theta ?? (json.state && json.state.theta));
    if (!Array.isArray(t) && Array.isArray(json)) t = json;
    if (!Array.isArray(t) || (t.length !== 8 && t.length !== 9) || !t.every(Number.isFinite)) {
      throw new Error("expected {\"theta\": [8 or 9 numbers]} or a learner checkpoint");
    }
    t = t.slice();
    if (t.length === 8) t.push(settings.theta[8]);
    if (t[8] < 0) throw new Error("θ9 (the variance) must be >= 0");
    return t;
  }

  function shareLink() {
    const hash = `theta=${settings.theta.map((v) => +v.toFixed(4)).join(",")}&u0=${settings.u0}&slope=${settings.slope}&slope_start=${settings.slopeStart}&incline=${Number(settings.incline)}&angles_from=${settings.anglesFrom}&posture=${settings.posture}`
      + (settings.posture === "custom" ? `&leg_offsets=${settings.legOffsets.join(",")}` : "") + `&fall_height=${settings.fallHeight}`
      + (settings.fallThighAngle === null ? "" : `&fall_thigh_angle=${settings.fallThighAngle}`);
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
      trainerFresh = true;
      resetWalker();
      persist();
    };
  }

  function wire() {
    $("play").onclick = () => { if (walker.fallen()) resetWalker(); setPlaying(!playing); };
    $("step").onclick = () => { setPlaying(false); stepWalker(1); updateReadouts(); draw(); };
    $("reset").onclick = () => { resetWalker(); updateReadouts(); };
    $("push").onclick = () => { try { walker.push(0.5); } catch (e) { showError(e.message); } };
    $("perturb").onchange = resetWalker;
    $("posture").onchange = () => {
      settings.posture = $("posture").value;
      $("custom-offsets").hidden = settings.posture !== "custom";
      trainerFresh = true;
      resetWalker();
      persist();
    };
    $("slope-form").onchange = () => {
      Object.assign(settings, SLOPE_FORMS[$("slope-form").value]);
      lockLearnerControls();
      trainerFresh = true;
      resetWalker();
      persist();
    };
    const withOffset = (i, v) => settings.legOffsets.map((old, k) => (k === i ? v : old));
    for (const [id, i] of [["offset-right", 0], ["offset-left", 1]]) {
      modelField(id, "", () => settings.legOffsets[i], (v) => legOffsetsError(withOffset(i, v)),
        (v) => { settings.legOffsets = withOffset(i, v); });
    }
    modelField("slope-start", " m", () => settings.slopeStart,
      (v, text) => (Number.isFinite(v) ? null : `slope start: enter a position in metres, got ${JSON.stringify(text)}`),
      (v) => { settings.slopeStart = v; });
    modelField("fall-height", " m", () => settings.fallHeight,
      (v, text) => (fallHeightError(v) === null ? null : `fall height: enter a height above 0 m, got ${JSON.stringify(text)}`),
      (v) => { settings.fallHeight = v; });
    modelField("fall-thigh-angle", " rad", () => settings.fallThighAngle,
      (v, text) => (fallThighAngleError(v) === null ? null : `thigh limit: enter an angle above 0 rad, or nothing for none, got ${JSON.stringify(text)}`),
      (v) => { settings.fallThighAngle = v; }, null);
    $("learner").onchange = () => {
      settings.learner = $("learner").value;
      trainerFresh = true;
      persist();
    };
    $("preset").onchange = () => {
      const p = $("preset").value;
      settings.theta = PRESETS[p].concat([settings.theta[8]]);
      settings.preset = p;
      syncSliders();
      trainerFresh = true;
      resetWalker();
      persist();
    };
    $("save-theta").onclick = () => download("cpg-biped-theta.json", JSON.stringify({ format: "cpg-biped-theta", theta: settings.theta, u0: settings.u0, slope: settings.slope, slope_start: settings.slopeStart, incline: settings.incline, angles_from: settings.anglesFrom, posture: settings.posture, leg_offsets: Array.from(legOffsets()), fall_height: settings.fallHeight, fall_thigh_angle: settings.fallThighAngle }, null, 2));
    $("load-theta").onchange = (ev) => readJsonFile(ev.target, (json) => {
      const theta = thetaFromJson(json);
      // The CLI's θ files (best.json, tested.json, a checkpoint) carry the model they came from:
      // the controls take it after the page's own members below (null: the page cannot show it).
      const cliModel = json.model === undefined ? undefined : wasm_bindgen.pageModelOfParams(JSON.stringify(json.model)) ?? null;
      const u0 = json.u0 ?? settings.u0, slope = json.slope ?? settings.slope;
      // Files saved before the posture or slope-form choice carry none: keep the current one.
      // A file with an incline but no angles_from was saved before that choice: slope normal.
      const posture = json.posture ?? settings.posture, incline = json.incline ?? settings.incline;
      const anglesFrom = json.angles_from ?? (json.incline === undefined ? settings.anglesFrom : "slope-normal");
      // A file with a slope but no slope_start was saved before that choice: docs/model.md's start.
      const slopeStart = json.slope_start ?? (json.slope === undefined ? settings.slopeStart : wasm_bindgen.defaultSlopeStart());
      if (!Number.isFinite(u0) || !Number.isFinite(slope) || Math.abs(slope) > 6) throw new Error("u0 and slope must be numbers, |slope| <= 6");
      if (!Number.isFinite(slopeStart)) throw new Error(`slope_start must be a number of metres, got ${JSON.stringify(slopeStart)}`);
      // A file with u0 but no fall_height was saved before that choice: docs/model.md's height.
      const fallHeight = json.fall_height ?? (json.u0 === undefined ? settings.fallHeight : wasm_bindgen.defaultFallHeight());
      const fallProblem = fallHeightError(fallHeight, "fall_height");
      if (fallProblem) throw new Error(fallProblem);
      // null is none; a file with u0 but no fall_thigh_angle was saved before the limit: none.
      const fallThighAngle = "fall_thigh_angle" in json ? json.fall_thigh_angle : (json.u0 === undefined ? settings.fallThighAngle : null);
      const thighProblem = fallThighAngleError(fallThighAngle, "fall_thigh_angle");
      if (thighProblem) throw new Error(thighProblem);
      if (typeof incline !== "boolean") throw new Error(`incline must be true or false, got ${JSON.stringify(incline)}`);
      const anglesProblem = anglesFromError(incline, anglesFrom);
      if (anglesProblem) throw new Error(anglesProblem);
      if (!POSTURES.includes(posture)) throw new Error(`posture must be one of ${POSTURES.join(", ")}, got ${JSON.stringify(posture)}`);
      // A file's custom posture needs its offsets; the other two have theirs, and a file with
      // no posture keeps the page's, offsets and all.
      const offsets = json.posture === "custom" ? json.leg_offsets : settings.legOffsets;
      const offsetsProblem = legOffsetsError(offsets);
      if (offsetsProblem) throw new Error(offsetsProblem);
      clearError();
      settings.u0 = u0; settings.slope = slope; settings.slopeStart = slopeStart; settings.incline = incline; settings.anglesFrom = anglesFrom; settings.posture = posture; settings.legOffsets = offsets.slice(); settings.fallHeight = fallHeight; settings.fallThighAngle = fallThighAngle;
      if (cliModel !== undefined) showModel(cliModel, "the θ file comes from a model the page has no controls for (its own terrain, posture or parameters): its θ is loaded, and the walker and the test task use the page's settings");
      applyTheta(theta); // syncs the controls, posture and slope form included
      resetWalker();
    });
    $("save-checkpoint").onclick = () => worker.postMessage({ type: "checkpoint" });
    $("load-checkpoint").onchange = (ev) => readJsonFile(ev.target, (json, text) => {
      if (!json || json.format !== "cpg-biped-learner-checkpoint") throw new Error("not a cpg-biped learner checkpoint");
      const best = bestWindow();
      if (best === null) return;
      if (training) toggleTraining();
      clearError();
      worker.postMessage({ type: "load", json: text, bestWindow: best });
    });
    $("train-toggle").onclick = toggleTraining;
    $("reset-critic").onclick = () => worker.postMessage({ type: "resetCritic" });
    $("use-best").onclick = () => { if (bestStretch) applyTheta(bestStretch.theta); resetWalker(); };
    $("test").onclick = toggleTest;
    $("png").onclick = () => $("scene").toBlob((b) => {
      const a = document.createElement("a");
      a.href = URL.createObjectURL(b);
      a.download = `cpg-biped-t${walker.time().toFixed(2)}.png`;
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

  async function main() {
    try {
      await load();
    } catch (e) {
      showError("could not start the simulator: " + (e.message || e));
      $("status").textContent = "failed to load";
      return;
    }
    buildSliders();
    buildLearnerChoice();
    $("best-window").value = String(wasm_bindgen.defaultBestWindow());
    restoreSettings();
    syncSliders();
    wire();
    resetWalker();
    $("status").textContent = "paused";
    drawCurves();
    requestAnimationFrame(frame);
    window.cpgBiped = { ready: true, settings: () => JSON.parse(JSON.stringify(settings)), walkerTime: () => walker.time(), fallen: () => walker.fallen(), physical: () => Array.from(walker.physical()) };
  }

  main();
})();
