// Benchmark (not a test): the wasm build's speed in headless Chromium, or Firefox ESR with
// `firefox` as the argument, for the README.
// `node tests/web/speed.mjs [firefox]` after scripts/build-web.sh. Prints three figures:
// - raw: `Walker.step` in a loop on the page's main thread (θ_HT, level ground), simulated s per s;
// - page: the page playing at speed "max" (stepping, trail, drawing), simulated s per s;
// - training: the page's worker training the paper's actor-critic from θ_HT, episodes per s
//   (5 s episodes, one core);
// - learn to walk: the wall time from the click on "Learn to walk" (CMA-ES from θ = 0, seed 1,
//   the default number of walk workers) to the learnt θ, which then walks 20 s of model time;
//   `SPEED_WORKERS=N` sets the workers.
import { launch, open, serve } from "./browser.mjs";

const WALL_S = Number(process.env.SPEED_WALL_S || 10);

const browser = await launch(process.argv[2] === "firefox" ? "firefox" : "chromium");
const server = await serve();
try {
  const { page, errors } = await open(browser.context, server.url);
  await page.selectOption("#posture", "taga");

  const raw = await page.evaluate((wallS) => {
    const ht = JSON.parse(wasm_bindgen.presets()).ht.concat([0]); // θ9 = 0: deterministic
    const level = JSON.stringify({ u0: 5.5, slope: 0, slope_start: 0.5, incline: false, angles_from: "slope-normal", leg_offsets: [0, 0], fall_height: 0.7, fall_thigh_angle: null });
    let simulated = 0;
    const t0 = performance.now();
    while (performance.now() - t0 < wallS * 1000) {
      const w = new wasm_bindgen.Walker(new Float64Array(ht), level, 1, false);
      w.step(2000); // 20 s of model time
      simulated += w.time();
      w.free();
    }
    return simulated / ((performance.now() - t0) / 1000);
  }, WALL_S);

  await page.selectOption("#speed", "max");
  await page.click("#play");
  const t0 = await page.evaluate(() => [performance.now(), window.cpgBiped.walkerTime()]);
  await page.waitForTimeout(WALL_S * 1000);
  const t1 = await page.evaluate(() => [performance.now(), window.cpgBiped.walkerTime()]);
  if (await page.evaluate(() => window.cpgBiped.fallen())) throw new Error("the walker fell while playing");
  await page.click("#play");
  const pageRate = (t1[1] - t0[1]) / ((t1[0] - t0[0]) / 1000);

  const episodes = async () => Number(await page.textContent("#episodes"));
  await page.selectOption("#learner", "default");
  await page.click("#train-toggle");
  await page.waitForFunction(() => Number(document.getElementById("episodes").textContent) > 0, null, { timeout: 30000 });
  const e0 = [Date.now(), await episodes()];
  await page.waitForTimeout(WALL_S * 1000);
  const e1 = [Date.now(), await episodes()];
  await page.click("#train-toggle");
  const training = (e1[1] - e0[1]) / ((e1[0] - e0[0]) / 1000);

  await page.selectOption("#preset", "ht");
  if (process.env.SPEED_WORKERS) await page.fill("#workers", process.env.SPEED_WORKERS);
  const workers = await page.inputValue("#workers");
  const clicked = Date.now();
  await page.click("#learn");
  await page.waitForFunction(() => /^done in /.test(document.getElementById("learn-status").textContent) || !document.getElementById("error").hidden, null, { timeout: 600000 });
  const learnS = (Date.now() - clicked) / 1000;
  const status = await page.textContent("#learn-status");
  if (!/^done in /.test(status)) throw new Error(await page.textContent("#error"));
  if ((await page.textContent("#play")) === "Pause") await page.click("#play");
  await page.click("#reset");
  await page.click("#play");
  await page.waitForFunction(() => window.cpgBiped.walkerTime() >= 20 || window.cpgBiped.fallen(), null, { timeout: 120000 });
  if (await page.evaluate(() => window.cpgBiped.fallen())) throw new Error("the learnt θ fell within 20 s");
  await page.click("#play");

  if (errors.length) throw new Error("console errors: " + errors.join("; "));
  console.log(`raw Walker.step: ${raw.toFixed(0)} simulated s per s`);
  console.log(`page at speed max: ${pageRate.toFixed(0)} simulated s per s`);
  console.log(`training in the worker: ${training.toFixed(1)} episodes per s`);
  console.log(`learn to walk: ${learnS.toFixed(1)} s from the click to the learnt θ with ${workers} workers (${status})`);
} finally {
  await browser.close();
  await server.close();
}
