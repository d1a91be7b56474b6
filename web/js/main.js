// Starts the page once the wasm is loaded; window.cpgBiped is the outside checks' handle.
"use strict";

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
  buildPresetChoice();
  $("workers").value = String(defaultWorkers());
  $("best-window").value = String(wasm_bindgen.defaultBestWindow());
  restoreSettings();
  syncSliders();
  wire();
  resetWalker();
  $("status").textContent = "paused";
  drawCurves();
  requestAnimationFrame(frame);
  window.cpgBiped = { ready: true, settings: () => JSON.parse(JSON.stringify(settings)), walkerTime: () => walker.time(), fallen: () => walker.fallen(), physical: () => Array.from(walker.physical()),
    // The batch learner's records so far ({iteration, episode, best, mean, stepSize, theta}), and
    // the walk workers' number.
    learningRows: () => (batch ? JSON.parse(JSON.stringify(batch.rows)) : []), workers: () => pool.workers.length };
}

main();
