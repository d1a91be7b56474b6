// The page's settings: checks of each field, the model JSON the wasm takes, what a
// loaded model shows, and persistence (localStorage, the share link).
"use strict";
scriptLoaded("settings");

/** A loaded checkpoint trains on its own model, and a θ file from the CLI comes with one:
 * the controls show it (wasm's `model` JSON), or, if the page has no controls for it
 * (`json` null), the message `unshown` says so. */
function showModel(json, unshown) {
  if (json === null) {
    showError(unshown);
    return;
  }
  const model = JSON.parse(json);
  const rough = roughOf(model.terrain);
  if (rough === undefined) {
    showError(unshown);
    return;
  }
  page.settings.rough = rough;
  Object.assign(page.settings, { u0: model.u0, slope: model.slope, incline: model.incline, anglesFrom: model.angles_from, fallHeight: model.fall_height, fallThighAngle: model.fall_thigh_angle });
  // Level ground and the incline have no slope start: the page keeps its own.
  if (!model.incline && model.slope !== 0) page.settings.slopeStart = model.slope_start ?? wasm_bindgen.defaultSlopeStart();
  const calibrated = Array.from(wasm_bindgen.calibratedLegOffsets());
  page.settings.posture = model.leg_offsets.every((v) => v === 0) ? "taga" : model.leg_offsets.every((v, i) => v === calibrated[i]) ? "turned" : "custom";
  if (page.settings.posture === "custom") page.settings.legOffsets = model.leg_offsets.slice();
}

/** The #ground amplitude of a model's `terrain` text (null or absent: 0, the slope), or
 * undefined if the page has no control for it (another spacing or seed, or amplitude). */
function roughOf(terrain) {
  if (terrain === null || terrain === undefined) return 0;
  const [kind, amplitude, spacing, seed] = String(terrain).split(":");
  const a = Number(amplitude);
  if (kind !== "rough" || Number(spacing) !== 0.3 || Number(seed) !== 1 || !ROUGH_AMPLITUDES.includes(a) || a === 0) return undefined;
  return a;
}

function persist() {
  try { localStorage.setItem(STORAGE_KEY, JSON.stringify(page.settings)); } catch (e) { /* storage may be off */ }
}

function validSettings(s) {
  return s && Array.isArray(s.theta) && s.theta.length === 9 && s.theta.every(Number.isFinite) && s.theta[8] >= 0
    && Number.isFinite(s.u0) && Number.isFinite(s.slope) && Math.abs(s.slope) <= 6 && Number.isFinite(s.slopeStart)
    && typeof s.incline === "boolean" && anglesFromError(s.incline, s.anglesFrom) === null && POSTURES.includes(s.posture)
    && legOffsetsError(s.legOffsets) === null && fallHeightError(s.fallHeight) === null
    && fallThighAngleError(s.fallThighAngle) === null && ROUGH_AMPLITUDES.includes(s.rough);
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
  page.settings.slopeStart = defaultSlopeStart;
  page.settings.fallHeight = defaultFallHeight;
  const hash = new URLSearchParams(location.hash.slice(1));
  if (hash.has("theta")) {
    const incline = { 0: false, 1: true }[hash.get("incline") ?? 0], anglesFrom = hash.get("angles_from") ?? "slope-normal";
    const slopeStart = hash.has("slope_start") ? Number(hash.get("slope_start")) : defaultSlopeStart;
    const legOffsets = hash.has("leg_offsets") ? hash.get("leg_offsets").split(",").map(Number) : [0, 0];
    const fallHeight = hash.has("fall_height") ? Number(hash.get("fall_height")) : defaultFallHeight;
    const fallThighAngle = hash.has("fall_thigh_angle") ? Number(hash.get("fall_thigh_angle")) : null;
    const rough = Number(hash.get("rough") ?? 0);
    const s = { theta: hash.get("theta").split(",").map(Number), u0: Number(hash.get("u0") ?? 5.5), slope: Number(hash.get("slope") ?? 0), slopeStart, incline, anglesFrom, posture: hash.get("posture") ?? "taga", legOffsets, fallHeight, fallThighAngle, rough, preset: "custom", learner: page.batchLearners[0] };
    if (s.theta.length === 8) s.theta.push(0);
    if (validSettings(s)) { page.settings = s; return; }
    showError("the link's θ, u0, slope, slope_start, incline, angles_from, posture, leg_offsets, fall_height, fall_thigh_angle or rough is not valid; using the defaults");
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
    if (s && s.rough === undefined) s.rough = 0; // saved before rough ground
    if (validSettings(s)) page.settings = Object.assign({ preset: "custom" }, s);
    if (!(page.settings.learner in page.learners) && !page.batchLearners.includes(page.settings.learner)) page.settings.learner = page.batchLearners[0]; // saved before the learner choice
  } catch (e) { /* ignore a corrupt entry */ }
}

// ---------- the walker ----------
/** Leg offsets (right, left; rad) of the chosen initial posture: docs/model.md's, turned as
 * calibrated in docs/results.md §2.2 (the values come from the core), or the custom ones. */
function legOffsets() {
  if (page.settings.posture === "turned") return wasm_bindgen.calibratedLegOffsets();
  return page.settings.posture === "custom" ? Float64Array.from(page.settings.legOffsets) : new Float64Array(2);
}

/** The model choices for the walker, the learner and the test task (wasm's `model` JSON).
 * Rough ground (#ground) replaces the slope: each trial of the test task and each learning
 * walk then draws its own profile, as the CLI's --terrain rough:A does. */
function modelJson() {
  const common = { u0: page.settings.u0, leg_offsets: Array.from(legOffsets()), fall_height: page.settings.fallHeight, fall_thigh_angle: page.settings.fallThighAngle };
  if (page.settings.rough > 0) {
    return JSON.stringify({ ...common, terrain: `rough:${page.settings.rough}` });
  }
  return JSON.stringify({ ...common, slope: page.settings.slope, slope_start: page.settings.incline ? null : page.settings.slopeStart, incline: page.settings.incline, angles_from: page.settings.anglesFrom });
}
