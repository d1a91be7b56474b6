// Starts the page once the wasm is loaded; window.cpgBiped is the outside checks' handle.
"use strict";
scriptLoaded("main");

async function main() {
  try {
    if (loadedScripts.length !== PAGE_SCRIPTS.length) throw new Error(`scripts missing: ${PAGE_SCRIPTS.filter((n) => !loadedScripts.includes(n)).join(", ")}`);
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
  window.cpgBiped = { ready: true, settings: () => JSON.parse(JSON.stringify(page.settings)), walkerTime: () => page.walker.time(), fallen: () => page.walker.fallen(), physical: () => Array.from(page.walker.physical()),
    // The batch learner's records so far ({iteration, episode, best, mean, stepSize, theta}), and
    // the walk workers' number.
    learningRows: () => (page.batch ? JSON.parse(JSON.stringify(page.batch.rows)) : []), workers: () => page.pool.workers.length };
}

main();
