// End-to-end tests of web/index.html in Debian's Chromium (headless), opened from file://
// and served over http on 127.0.0.1; the first group also in Debian's Firefox ESR.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import { execFileSync } from "node:child_process";
import path from "node:path";
import { downloadBy, launch, open, serve, WEB, ROOT } from "./browser.mjs";

let browser, firefox, server;
before(async () => {
  browser = await launch();
  firefox = await launch("firefox");
  server = await serve();
});
after(async () => {
  await browser.close();
  await firefox.close();
  await server.close();
});

/** The browsers (launched in `before`), and a test title in one: Chromium's bare, as before
 * Firefox was added. */
const engines = { Chromium: () => browser, Firefox: () => firefox };
const titled = (engine, title) => (engine === "Chromium" ? title : `${engine} ${title}`);

const targets = {
  "file://": () => "file://" + path.join(WEB, "index.html"),
  http: () => server.url,
};

const num = async (page, id) => Number(await page.textContent("#" + id));

async function setRange(page, id, value) {
  await page.$eval("#" + id, (el, v) => { el.value = String(v); el.dispatchEvent(new Event("input")); }, value);
}

/** θ of `preset` with θ9 = 0.01 (the test tasks'), Taga's posture, the height-profile
 * slope of `slope` degrees from 0.5 m: earlier tests on this origin leave their settings in
 * localStorage. */
async function setUpTest(page, preset, slope = 0) {
  await page.selectOption("#preset", preset);
  await setRange(page, "theta-9", 0.01);
  await page.selectOption("#posture", "taga");
  await page.selectOption("#ground", "0");
  await page.selectOption("#slope-form", "profile");
  await setNumber(page, "slope-start", 0.5);
  await setRange(page, "slope", slope);
}

/** Types `value` into the number field `id` and commits it (its change event). */
async function setNumber(page, id, value) {
  await page.$eval("#" + id, (el, v) => { el.value = String(v); el.dispatchEvent(new Event("change")); }, value);
}

/** The page's test task with 20 trials (the #trials field set to 20): its success count. */
async function pageTestTask(page) {
  await page.evaluate(() => { document.getElementById("test-result").textContent = ""; });
  await page.click("#test");
  await page.waitForFunction(() => /of 20 walked/.test(document.getElementById("test-result").textContent), null, { timeout: 60000 });
  return Number((await page.textContent("#test-result")).split(" ")[0]);
}

/** The CLI's count for the same task: 20 trials of `theta`, θ9 = 0.01, seed 1. */
function cliTestTask(theta, extra) {
  return cliTestSummary(theta, ["--trials", "20", ...extra]).successes;
}

/** `cpg-biped evaluate --json` of `theta` with θ9 = 0.01 and seed 1, as the page runs it. */
function cliTestSummary(theta, extra) {
  return JSON.parse(execFileSync(path.join(ROOT, "target", "release", "cpg-biped"),
    ["evaluate", "--theta", theta, "--variance", "0.01", "--seed", "1", "--json", ...extra]));
}

async function runModelTime(page, seconds) {
  await page.selectOption("#speed", "max");
  await page.click("#play");
  await page.waitForFunction((s) => window.cpgBiped.walkerTime() >= s - 1e-9 || window.cpgBiped.fallen(), seconds, { timeout: 60000 });
  // Pause, unless a fall already paused it (a click would then start over from a reset).
  if (!(await page.evaluate(() => window.cpgBiped.fallen()))) await page.click("#play");
}

/** `cpg-biped train --learner cma-es` with `args` (run once per args, then remembered): its
 * best.json, the path of that file, and curve.csv's rows as {episode, iteration, theta}. */
const cliRuns = new Map();
function cliLearnt(args) {
  const key = args.join(" ");
  if (!cliRuns.has(key)) {
    const dir = fs.mkdtempSync(path.join(ROOT, "target", "tmp-page-learn-"));
    execFileSync(path.join(ROOT, "target", "release", "cpg-biped"),
      ["train", "--learner", "cma-es", ...args, "--episodes", "5000", "--out", dir, "--quiet"]);
    const bestPath = path.join(dir, "best.json");
    cliRuns.set(key, { best: JSON.parse(fs.readFileSync(bestPath, "utf8")), bestPath, rows: curveRows(dir) });
  }
  return cliRuns.get(key);
}

/** A batch learner's curve.csv in `dir` as {episode, iteration, theta} rows. */
function curveRows(dir) {
  const lines = fs.readFileSync(path.join(dir, "curve.csv"), "utf8").trim().split("\n");
  const header = lines[0].split(",");
  const at = (name) => header.indexOf(name);
  return lines.slice(1).map((l) => l.split(",")).map((f) => ({
    episode: Number(f[at("episode")]), iteration: Number(f[at("iteration")]),
    theta: Array.from({ length: 9 }, (_, k) => Number(f[at(`theta_${k + 1}`)])),
  }));
}

/** The page's batch-learner records are the CLI's curve.csv rows (θ to its 9 decimals). */
function assertRowsMatch(pageRows, cliRows, what) {
  assert.ok(pageRows.length > 0 && pageRows.length <= cliRows.length, `${what}: ${pageRows.length} rows, the CLI ${cliRows.length}`);
  pageRows.forEach((r, i) => {
    assert.equal(r.episode, cliRows[i].episode, `${what}: row ${i + 1}'s episodes`);
    assert.equal(r.iteration, cliRows[i].iteration, `${what}: row ${i + 1}'s iteration`);
    r.theta.forEach((v, k) => assert.ok(Math.abs(v - cliRows[i].theta[k]) <= 6e-10, `${what}: row ${i + 1} θ${k + 1}: page ${v}, curve.csv ${cliRows[i].theta[k]}`));
  });
}

/** Waits until the batch learner's run is done (its status line says so); returns the line. */
async function learnt(page, timeoutS = 300) {
  await page.waitForFunction(() => /^done in /.test(document.getElementById("learn-status").textContent)
    || !document.getElementById("error").hidden, null, { timeout: timeoutS * 1000 });
  assert.equal(await page.isHidden("#error"), true, await page.textContent("#error"));
  return page.textContent("#learn-status");
}

/** Pauses the walker if it plays (the learner plays its best walker). */
async function pause(page) {
  if ((await page.textContent("#play")) === "Pause") await page.click("#play");
}

// The page's own tests: each in Chromium and in Firefox, from file:// and over http.
for (const [engine, launched] of Object.entries(engines)) for (const [scheme, url] of Object.entries(targets)) {
  const name = titled(engine, scheme);
  const context = () => launched().context;
  test(`${name}: loads without console errors, plays, animates`, async () => {
    const { page, errors } = await open(context(), url());
    assert.equal(await page.textContent("#status"), "paused");
    const before = await page.locator("#scene").screenshot();
    const x0 = await num(page, "distance");
    await page.click("#play");
    await page.waitForFunction(() => Number(document.getElementById("distance").textContent) > 0.3, null, { timeout: 10000 });
    const after = await page.locator("#scene").screenshot();
    assert.ok((await num(page, "distance")) > x0, "hip x did not increase");
    assert.notDeepEqual(before, after, "the canvas did not change");
    if (engine === "Chromium" && scheme === "http") {
      fs.mkdirSync(path.join(ROOT, "target"), { recursive: true });
      await page.waitForTimeout(1500);
      await page.screenshot({ path: path.join(ROOT, "target", "page.png") });
    }
    assert.deepEqual(errors, []);
    await page.close();
  });

  test(`${name}: θ_HT walks 20 s of model time; +2.9° up-slope makes it fall`, async () => {
    const { page, errors } = await open(context(), url());
    await page.selectOption("#preset", "ht");
    await runModelTime(page, 20);
    assert.equal(await page.evaluate(() => window.cpgBiped.fallen()), false, "θ_HT fell on level ground");
    assert.ok((await num(page, "time")) >= 20);
    assert.ok((await num(page, "distance")) > 20);

    await setRange(page, "slope", 2.9);
    assert.equal(await page.evaluate(() => window.cpgBiped.settings().slope), 2.9);
    await runModelTime(page, 20);
    assert.equal(await page.evaluate(() => window.cpgBiped.fallen()), true, "no fall on a 2.9° up-slope");
    assert.match(await page.textContent("#status"), /fell at t = /);
    assert.deepEqual(errors, []);
    await page.close();
  });

  test(`${name}: training updates the curves and counter while the UI responds`, async (t) => {
    const { page, errors } = await open(context(), url());
    // From θ = 0 on level ground, not the settings the last test left: a learner that stops on
    // its check within the first 100 episodes would turn the controls on again before they are
    // looked at.
    await setUpTest(page, "zero");
    const blank = await page.locator("#curve-steps").screenshot();
    await page.click("#train-toggle");
    // Responsive during training: a click is handled within 200 ms, timed in the page from the
    // click event's timestamp to the first frame after the readout changed (so the test
    // harness's own round trips, which grow with the machine's load, are not counted).
    await page.evaluate(() => {
      window.stepLatencies = [];
      let clickedAt = null;
      document.getElementById("step").addEventListener("click", (e) => { clickedAt = e.timeStamp; }, true);
      new MutationObserver(() => {
        if (clickedAt === null) return;
        const at = clickedAt;
        clickedAt = null;
        requestAnimationFrame(() => window.stepLatencies.push(performance.now() - at));
      }).observe(document.getElementById("time"), { childList: true, characterData: true, subtree: true });
    });
    for (let i = 0; i < 3; i++) {
      await page.waitForTimeout(300);
      const t0 = await num(page, "time");
      await page.click("#step");
      try {
        await page.waitForFunction((t) => Number(document.getElementById("time").textContent) > t, t0, { timeout: 2000 });
        await page.waitForFunction((n) => window.stepLatencies.length > n, i, { timeout: 2000 });
      } catch (e) {
        // Say what the page showed, so that a miss can be told from a slow machine.
        const shown = await page.evaluate(() => ({
          time: document.getElementById("time").textContent,
          episodes: document.getElementById("episodes").textContent,
          stepDisabled: document.getElementById("step").disabled,
          latencies: window.stepLatencies,
        }));
        throw new Error(`click ${i + 1} on Step (time was ${t0}): ${e.message}; the page showed ${JSON.stringify(shown)}`);
      }
    }
    const latencies = (await page.evaluate(() => window.stepLatencies)).map(Math.round);
    assert.equal(latencies.length, 3, `click latencies ${latencies} ms`);
    t.diagnostic(`click latencies ${latencies} ms`);
    await page.waitForFunction(() => Number(document.getElementById("episodes").textContent) >= 50, null, { timeout: 60000 });
    // The learner sets θ and keeps its model while it trains: their controls are off.
    const learnerControls = ["#theta-1", "#theta-9", "#slope", "#u0", "#preset", "#posture", "#slope-form", "#ground", "#slope-start", "#fall-height", "#fall-thigh-angle", "#learner", "#load-theta"];
    for (const id of learnerControls) assert.equal(await page.isDisabled(id), true, `${id} is on while training`);
    assert.equal(await page.isDisabled("#test"), false, "the test task runs beside training");
    await page.click("#train-toggle");
    for (const id of learnerControls) assert.equal(await page.isDisabled(id), false, `${id} is off after Stop`);
    assert.ok(Math.max(...latencies) < 200, `click latencies ${latencies} ms`);
    assert.ok((await num(page, "eps-rate")) > 0);
    const drawn = await page.locator("#curve-steps").screenshot();
    assert.notDeepEqual(blank, drawn, "the learning curve was not drawn");
    // θ follows the learner.
    const theta = await page.evaluate(() => window.cpgBiped.settings().theta);
    assert.notDeepEqual(theta.slice(0, 8), [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5]);
    assert.deepEqual(errors, []);
    await page.close();
  });

  // "Learn to walk" is `cpg-biped train --learner cma-es --from zero --seed 1`: the same
  // records, the same θ, and that θ walks 20 s from the initial posture. A whole run takes
  // 40–90 s, so it runs in Chromium from file:// and in Firefox over http (Chromium over http
  // learns in the tests of 1 and 2 workers and of the slope, below).
  if ((engine === "Chromium") === (scheme === "file://")) test(`${name}: "Learn to walk" learns train's θ from zero, which walks 20 s`, async (t) => {
    const { page, errors } = await open(context(), url());
    await setUpTest(page, "ht");
    await setNumber(page, "seed", 1);
    const t0 = Date.now();
    await page.click("#learn");
    assert.equal(await page.inputValue("#learner"), "cma-es", "the recommended learner");
    assert.equal(await page.textContent("#train-toggle"), "Stop training");
    await page.waitForFunction(() => /^generation \d+ · best walk \d+\.\d s · \d+ episodes/.test(document.getElementById("learn-status").textContent), null, { timeout: 30000 });
    // While it learns, the canvas plays the best walker so far.
    await page.waitForFunction(() => window.cpgBiped.walkerTime() > 0.5, null, { timeout: 30000 });
    const status = await learnt(page);
    t.diagnostic(`${status} (${((Date.now() - t0) / 1000).toFixed(1)} s in the test)`);
    const cli = cliLearnt(["--from", "zero", "--seed", "1"]);
    assert.match(status, new RegExp(`^done in [\\d.]+ s: ${cli.best.selected_by} · generation \\d+ · best walk 100\\.0 s · ${cli.best.episode} episodes$`));
    assertRowsMatch(await page.evaluate(() => window.cpgBiped.learningRows()), cli.rows, name);
    assert.equal(await num(page, "episodes"), cli.best.episode);
    assert.equal(await num(page, "best-walk"), 100, "the passed check's walks");
    assert.equal(await page.textContent("#train-toggle"), "Start training", "it stopped by itself");
    await page.evaluate(() => { document.getElementById("theta-1").value = "0"; document.getElementById("theta-1").dispatchEvent(new Event("input")); });
    await page.click("#use-best");
    assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings().theta), cli.best.theta);
    await pause(page);
    await page.click("#reset");
    await runModelTime(page, 20);
    assert.equal(await page.evaluate(() => window.cpgBiped.fallen()), false, "the learnt θ fell");
    assert.ok((await num(page, "time")) >= 20);
    if (engine === "Chromium") {
      // Test task, Save θ and Share link work on the learnt θ.
      assert.equal(await pageTestTask(page), cliTestTask(cli.bestPath, ["--limit", "20"]));
      const saved = JSON.parse(fs.readFileSync(await downloadBy(page, "#save-theta", null), "utf8"));
      assert.deepEqual(saved.theta, cli.best.theta);
      await page.click("#share");
      const hash = new URLSearchParams(new URL(await page.inputValue("#share-url")).hash.slice(1));
      assert.deepEqual(hash.get("theta").split(",").map(Number), cli.best.theta.map((v) => +v.toFixed(4)));
    }
    assert.deepEqual(errors, []);
    await page.close();
  });

  test(`${name}: save then load θ round-trips; malformed JSON is refused visibly`, async () => {
    const { page, errors } = await open(context(), url());
    await page.selectOption("#preset", "rl-slope");
    await setRange(page, "theta-9", 0.012);
    await page.selectOption("#posture", "turned");
    await page.selectOption("#slope-form", "profile");
    await setNumber(page, "slope-start", 2);
    await setNumber(page, "fall-height", 0.8);
    await setNumber(page, "fall-thigh-angle", 1.5);
    await page.selectOption("#slope-form", "incline-gravity");
    assert.equal(await page.isDisabled("#slope-start"), true, "an incline has no slope start");
    const saved = await page.evaluate(() => window.cpgBiped.settings());
    assert.equal(saved.slopeStart, 2);
    assert.equal(saved.posture, "turned");
    assert.equal(saved.incline, true);
    assert.equal(saved.anglesFrom, "gravity");
    const file = await downloadBy(page, "#save-theta", launched().downloads);
    assert.equal(JSON.parse(fs.readFileSync(file, "utf8")).posture, "turned");
    assert.equal(JSON.parse(fs.readFileSync(file, "utf8")).incline, true);
    assert.equal(JSON.parse(fs.readFileSync(file, "utf8")).angles_from, "gravity");
    assert.equal(JSON.parse(fs.readFileSync(file, "utf8")).slope_start, 2);
    assert.equal(JSON.parse(fs.readFileSync(file, "utf8")).fall_height, 0.8);
    assert.equal(JSON.parse(fs.readFileSync(file, "utf8")).fall_thigh_angle, 1.5);
    // The CLI reads the page's θ file with its model: refused without the page's options,
    // tested with them (θ9 the file's).
    const evaluateFile = (...args) => execFileSync(path.join(ROOT, "target", "release", "cpg-biped"),
      ["evaluate", "--theta", file, "--trials", "1", "--limit", "1", "--json", ...args], { stdio: "pipe" }).toString();
    assert.throws(() => evaluateFile(), (e) => /is from another model: this command's with --fall-height 0.8 --fall-thigh-angle 1.5 --leg-offsets=-0.08,-0.04; give those options/.test(e.stderr.toString()));
    const cli = JSON.parse(evaluateFile("--fall-height", "0.8", "--fall-thigh-angle", "1.5", "--leg-offsets=-0.08,-0.04"));
    assert.deepEqual(cli.theta, saved.theta);
    await page.selectOption("#preset", "zero");
    await setNumber(page, "fall-height", 0.7);
    await setNumber(page, "fall-thigh-angle", "");
    await page.selectOption("#posture", "taga");
    await page.selectOption("#slope-form", "profile");
    await setNumber(page, "slope-start", 0.5);
    assert.deepEqual((await page.evaluate(() => window.cpgBiped.settings().theta)).slice(0, 8), [0, 0, 0, 0, 0, 0, 0, 0]);
    await page.setInputFiles("#load-theta", file);
    await page.waitForFunction((t) => window.cpgBiped.settings().theta[2] === t, saved.theta[2]);
    const loaded = await page.evaluate(() => window.cpgBiped.settings());
    assert.deepEqual(loaded.theta, saved.theta);
    assert.equal(loaded.posture, "turned", "the θ file's posture was not restored");
    assert.equal(await page.inputValue("#posture"), "turned");
    assert.equal(await page.inputValue("#slope-form"), "incline-gravity", "the θ file's slope form was not restored");
    assert.equal(await page.inputValue("#theta-3"), String(saved.theta[2]));
    assert.equal(await page.inputValue("#slope-start"), "2", "the θ file's slope start was not restored");
    assert.equal(await page.inputValue("#fall-height"), "0.8", "the θ file's fall height was not restored");
    assert.equal(await page.inputValue("#fall-thigh-angle"), "1.5", "the θ file's thigh limit was not restored");

    await page.setInputFiles("#load-theta", { name: "broken.json", mimeType: "application/json", buffer: Buffer.from("{\"theta\": [1, 2,") });
    await page.waitForSelector("#error:not([hidden])");
    assert.match(await page.textContent("#error"), /broken\.json: not valid JSON.*nothing was changed/);
    assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings()), loaded);
    await page.setInputFiles("#load-theta", { name: "wrong.json", mimeType: "application/json", buffer: Buffer.from("{\"theta\": [1, 2]}") });
    await page.waitForFunction(() => /wrong\.json/.test(document.getElementById("error").textContent));
    assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings()), loaded);
    const badPosture = JSON.stringify({ theta: saved.theta, posture: "sideways" });
    await page.setInputFiles("#load-theta", { name: "posture.json", mimeType: "application/json", buffer: Buffer.from(badPosture) });
    await page.waitForFunction(() => /posture\.json.*posture must be one of taga, turned/.test(document.getElementById("error").textContent));
    assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings()), loaded);
    const badIncline = JSON.stringify({ theta: saved.theta, incline: "yes" });
    await page.setInputFiles("#load-theta", { name: "incline.json", mimeType: "application/json", buffer: Buffer.from(badIncline) });
    await page.waitForFunction(() => /incline\.json.*incline must be true or false/.test(document.getElementById("error").textContent));
    assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings()), loaded);
    for (const [name, bad, message] of [
      ["angles.json", { angles_from: "up" }, /angles\.json.*angles_from must be one of slope-normal, gravity, got "up"/],
      ["profile-gravity.json", { incline: false, angles_from: "gravity" }, /profile-gravity\.json.*angles_from "gravity" needs incline true/],
      ["start.json", { slope_start: "far" }, /start\.json.*slope_start must be a number of metres, got "far"/],
      ["legs.json", { posture: "custom" }, /legs\.json.*leg_offsets must be two numbers \(right, left; rad\), got undefined/],
      ["legs-far.json", { posture: "custom", leg_offsets: [0, -0.7] }, /legs-far\.json.*left leg offset must be a number of rad within ±0.5, got -0.7/],
      ["fall.json", { fall_height: 0 }, /fall\.json.*fall_height must be a number of metres above 0, got 0/],
      ["thigh.json", { fall_thigh_angle: -1 }, /thigh\.json.*fall_thigh_angle must be a number of rad above 0, or none, got -1/],
      ["huge.json", { theta: [...saved.theta.slice(0, 8), 1e308] }, /huge\.json.*theta\[8\] \(theta_9\).*\[0, 10\]/],
    ]) {
      await page.setInputFiles("#load-theta", { name, mimeType: "application/json", buffer: Buffer.from(JSON.stringify({ theta: saved.theta, ...bad })) });
      await page.waitForFunction((m) => new RegExp(m).test(document.getElementById("error").textContent), message.source);
      assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings()), loaded);
    }
    // A custom posture comes with its offsets.
    await page.setInputFiles("#load-theta", { name: "custom.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify({ theta: saved.theta, posture: "custom", leg_offsets: [-0.02, 0.03] })) });
    await page.waitForFunction(() => window.cpgBiped.settings().posture === "custom");
    assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings().legOffsets), [-0.02, 0.03]);
    assert.equal(await page.inputValue("#offset-left"), "0.03");
    // A file with θ alone keeps that custom posture and its offsets.
    await page.setInputFiles("#load-theta", { name: "bare.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify({ theta: [...saved.theta.slice(0, 8), 0.015] })) });
    await page.waitForFunction(() => window.cpgBiped.settings().theta[8] === 0.015);
    assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings().legOffsets), [-0.02, 0.03]);
    assert.equal(await page.isHidden("#error"), true);
    await page.selectOption("#posture", "turned");
    // A file saved before the angles-from choice, with an incline, reads it from the normal.
    await page.setInputFiles("#load-theta", { name: "older.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify({ theta: saved.theta, incline: true })) });
    await page.waitForFunction(() => window.cpgBiped.settings().anglesFrom === "slope-normal");
    assert.equal(await page.inputValue("#slope-form"), "incline");
    // One saved before the slope-start choice, with a slope, had docs/model.md's start.
    await page.setInputFiles("#load-theta", { name: "oldest.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify({ theta: saved.theta, slope: 2.9, incline: false })) });
    await page.waitForFunction(() => window.cpgBiped.settings().slopeStart === 0.5);
    assert.equal(await page.inputValue("#slope-start"), "0.5");
    // One with u0 but saved before the fall-height choice had docs/model.md's 0.7 m.
    await page.setInputFiles("#load-theta", { name: "unfallen.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify({ theta: saved.theta, u0: 5.5, fall_height: 0.8 })) });
    await page.waitForFunction(() => window.cpgBiped.settings().fallHeight === 0.8);
    await page.setInputFiles("#load-theta", { name: "older-fall.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify({ theta: saved.theta, u0: 5.5 })) });
    await page.waitForFunction(() => window.cpgBiped.settings().fallHeight === 0.7);
    assert.equal(await page.inputValue("#fall-height"), "0.7");
    // ... and no thigh limit.
    assert.equal(await page.evaluate(() => window.cpgBiped.settings().fallThighAngle), null);
    assert.equal(await page.inputValue("#fall-thigh-angle"), "");
    await page.selectOption("#slope-form", "profile"); // later tests on this origin start from the profile
    await setRange(page, "slope", 0);
    assert.deepEqual(errors, []);
    await page.close();
  });
}

// The shipped bundle (wasm-opt -O3) computes what the native core computes, bit for bit: the
// golden θ_HT trajectory that core/tests/golden.rs checks natively; in both engines.
for (const [engine, launched] of Object.entries(engines)) test(titled(engine, "http: the page's wasm reproduces the native golden trajectory bit for bit"), async () => {
  const { page, errors } = await open(launched().context, server.url);
  const golden = JSON.parse(fs.readFileSync(path.join(ROOT, "core", "tests", "golden", "ht_5s.json"), "utf8"));
  const rows = await page.evaluate(() => {
    const ht = JSON.parse(wasm_bindgen.presets()).ht.concat([0]);
    const level = JSON.stringify({ u0: 5.5, slope: 0, slope_start: 0.5, incline: false, angles_from: "slope-normal", leg_offsets: [0, 0], fall_height: 0.7, fall_thigh_angle: null });
    const w = new wasm_bindgen.Walker(new Float64Array(ht), level, 0, false);
    const bits = new DataView(new ArrayBuffer(8));
    const hex = (v) => { bits.setFloat64(0, v); return bits.getBigUint64(0).toString(16).padStart(16, "0"); };
    const out = [];
    for (let i = 0; i < 50; i++) { w.step(10); out.push(Array.from(w.physical(), hex)); }
    w.free();
    return out;
  });
  assert.equal(rows.length, golden.length);
  rows.forEach((row, i) => assert.deepEqual(row, golden[i], `t = ${(i + 1) / 10} s`));
  assert.deepEqual(errors, []);
  await page.close();
});

// The start-posture choice reaches the walker, the learner and the test task, and the page's
// test task (wasm) counts exactly what the CLI (native) counts, for both postures.
test("http: the start posture turns the legs; the test task matches the CLI's", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setUpTest(page, "rl-flat");
  await page.fill("#trials", "20");
  const testTask = () => pageTestTask(page);
  const cli = (extra) => cliTestTask("rl-flat", extra);
  const taga = await page.evaluate(() => window.cpgBiped.physical());
  const tagaCount = await testTask();
  await page.selectOption("#posture", "turned");
  assert.equal(await page.evaluate(() => window.cpgBiped.settings().posture), "turned");
  const turned = await page.evaluate(() => window.cpgBiped.physical());
  // x1, h1, a2 (right thigh), a3 (left thigh): the right leg 0.08 rad and the left 0.04 rad
  // further forward, the hip lower.
  assert.ok(Math.abs(turned[2] - (taga[2] - 0.08)) < 1e-12 && Math.abs(turned[3] - (taga[3] - 0.04)) < 1e-12);
  assert.ok(turned[1] < taga[1] - 0.003, `hip ${taga[1]} -> ${turned[1]}`);
  const turnedCount = await testTask();
  assert.equal(tagaCount, cli([]), "Taga's posture: page and CLI differ");
  assert.equal(turnedCount, cli(["--leg-offsets=-0.08,-0.04"]), "turned posture: page and CLI differ");
  assert.ok(turnedCount >= tagaCount + 6, `${tagaCount} -> ${turnedCount}`);
  // Offsets of one's own: the CLI's --leg-offsets; a value beyond ±0.5 rad is refused.
  await page.selectOption("#posture", "custom");
  await setNumber(page, "offset-right", -0.04);
  await setNumber(page, "offset-left", 0.04);
  assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings().legOffsets), [-0.04, 0.04]);
  const custom = await page.evaluate(() => window.cpgBiped.physical());
  assert.ok(Math.abs(custom[2] - (taga[2] - 0.04)) < 1e-12 && Math.abs(custom[3] - (taga[3] + 0.04)) < 1e-12);
  assert.equal(await testTask(), cli(["--leg-offsets=-0.04,0.04"]), "custom posture: page and CLI differ");
  await setNumber(page, "offset-left", 0.6);
  assert.match(await page.textContent("#error"), /^left leg offset must be a number of rad within ±0.5, got 0.6; it stays 0.04/);
  assert.equal(await page.inputValue("#offset-left"), "0.04");
  assert.match(await page.evaluate(() => { document.getElementById("share").click(); return location.hash; }), /posture=custom&leg_offsets=-0.04,0.04/);
  await page.selectOption("#posture", "turned");
  assert.match(await page.evaluate(() => { document.getElementById("share").click(); return location.hash; }), /posture=turned/);
  assert.deepEqual(errors, []);
  await page.close();
});

// The test task's time limit is the CLI's --limit (same successes, same mean walking time,
// bit for bit); a long test shows its progress and stops within a trial; a bad limit is refused.
test("http: the test task takes a time limit, shows progress and stops", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setUpTest(page, "rl-flat");
  await page.fill("#trials", "8");
  await page.fill("#limit", "30");
  await page.click("#test");
  await page.waitForFunction(() => document.getElementById("test-result").dataset.summary, null, { timeout: 60000 });
  const shown = JSON.parse(await page.$eval("#test-result", (el) => el.dataset.summary));
  const cli = cliTestSummary("rl-flat", ["--trials", "8", "--limit", "30"]);
  assert.deepEqual([shown.successes, shown.trials, shown.mean_walk_time_s, shown.limit_s], [cli.successes, 8, cli.mean_walk_time_s, 30]);
  assert.ok(cli.successes > 0 && cli.successes < 8, `θ_RL^flat should both fall and walk: ${cli.successes} of 8`);
  assert.match(await page.textContent("#test-result"), new RegExp(`^${cli.successes} of 8 walked 30 s \\(mean ${cli.mean_walk_time_s.toFixed(2)} s\\)$`));
  // θ_HT walks for minutes: a 1000 s test shows progress and stops inside its first trial.
  await page.selectOption("#preset", "ht");
  await page.fill("#trials", "3");
  await page.fill("#limit", "1000");
  await page.click("#test");
  assert.equal(await page.textContent("#test"), "Stop test");
  await page.waitForFunction(() => /^running… 0 of 3 trials done$/.test(document.getElementById("test-result").textContent), null, { timeout: 10000 });
  await page.waitForTimeout(500);
  const t0 = Date.now();
  await page.click("#test");
  await page.waitForFunction(() => /^stopped after 0 of 3 trials$/.test(document.getElementById("test-result").textContent), null, { timeout: 5000 });
  assert.ok(Date.now() - t0 < 2000, `stopping took ${Date.now() - t0} ms`);
  assert.equal(await page.textContent("#test"), "Test task");
  // A bad limit is refused, naming the field, and nothing runs.
  await page.fill("#limit", "0");
  await page.click("#test");
  assert.match(await page.textContent("#error"), /^limit: /);
  assert.equal(await page.textContent("#test-result"), "stopped after 0 of 3 trials");
  assert.equal(await page.textContent("#test"), "Test task");
  assert.deepEqual(errors, []);
  await page.close();
});

/** The model number field `id` (settings member `key`) against the CLI: 20 trials of θ_HT at
 * the field's value on opening (`opening`) and at `value`, each the CLI's count with `args` and
 * with `args` plus `option value`. A blank or bad `refused` is refused with `message`, the
 * field keeping `value`; the link carries it (`linked`), and a page opened from the link has
 * it. Returns the two counts. */
async function fieldAgainstCli(page, { id, key, opening, value, option, args, refused, message, linked, theta = "ht" }) {
  await page.fill("#trials", "20");
  await page.fill("#limit", "20");
  assert.equal(await page.inputValue("#" + id), String(opening));
  const before = await pageTestTask(page);
  await setNumber(page, id, value);
  assert.equal(await page.evaluate((k) => window.cpgBiped.settings()[k], key), value);
  const after = await pageTestTask(page);
  assert.equal(before, cliTestTask(theta, args), `${id} ${opening}: page and CLI differ`);
  assert.equal(after, cliTestTask(theta, [...args, option, String(value)]), `${id} ${value}: page and CLI differ`);
  await setNumber(page, id, refused);
  assert.match(await page.textContent("#error"), message);
  assert.equal(await page.inputValue("#" + id), String(value));
  const link = await page.evaluate(() => { document.getElementById("share").click(); return location.href; });
  assert.match(link, linked);
  const other = await open(browser.context, link);
  assert.equal(await other.page.evaluate((k) => window.cpgBiped.settings()[k], key), value);
  assert.equal(await other.page.inputValue("#" + id), String(value));
  await other.page.close();
  return [before, after];
}

// Where the height-profile slope starts reaches the walker and the test task, which counts
// what the CLI's --slope-start counts; the link carries it; a blank start is refused.
test("http: the slope start moves the slope; the test task matches the CLI's --slope-start", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setUpTest(page, "ht", -5.7);
  const [near, far] = await fieldAgainstCli(page, {
    id: "slope-start", key: "slopeStart", opening: 0.5, value: 2, option: "--slope-start", args: ["--slope", "-5.7"],
    refused: "", message: /^slope start: enter a position in metres, got ""; it stays 2 m/, linked: /slope_start=2&/,
  });
  assert.ok(near >= far + 10, `θ_HT down 5.7° from 0.5 m ${near}, from 2 m ${far}`);
  // Later tests on this origin start from level ground and docs/model.md's slope start.
  await setNumber(page, "slope-start", 0.5);
  await setRange(page, "slope", 0);
  assert.deepEqual(errors, []);
  await page.close();
});

// Rough ground replaces the slope: the walker walks it and the canvas draws it, the test
// task counts what the CLI's --terrain rough:A counts (each trial its own profile), the link
// carries it, and a θ file from a rough model brings it.
test("http: rough ground reaches the walker, the drawing and the test task as the CLI's --terrain", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setUpTest(page, "ht");
  await pause(page);
  const level = await page.locator("#scene").screenshot();
  await page.selectOption("#ground", "0.03");
  assert.equal(await page.isDisabled("#slope"), true, "rough ground replaces the slope");
  assert.equal(await page.isDisabled("#slope-form"), true);
  await runModelTime(page, 8);
  assert.equal(await page.evaluate(() => window.cpgBiped.fallen()), true, "θ_HT falls on ±3 cm within 8 s");
  const rough = await page.locator("#scene").screenshot();
  assert.notDeepEqual(level, rough, "the rough ground was not drawn");
  const ours = await pageTestTask(page);
  assert.equal(ours, cliTestTask("ht", ["--terrain", "rough:0.03"]));
  await page.click("#share");
  assert.match(await page.inputValue("#share-url"), /&rough=0.03$/);
  // Back to the slope for the later tests on this origin.
  await page.selectOption("#ground", "0");
  assert.equal(await page.isDisabled("#slope"), false);
  assert.deepEqual(errors, []);
  await page.close();
});

// The fall height reaches the walker and the test task, which counts what the CLI's
// --fall-height counts; the link carries it; a height of 0 is refused.
test("http: the fall height ends trials where the CLI's --fall-height does", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setUpTest(page, "ht");
  const [low, high] = await fieldAgainstCli(page, {
    id: "fall-height", key: "fallHeight", opening: 0.7, value: 0.9, option: "--fall-height", args: [],
    refused: 0, message: /^fall height: enter a height above 0 m, got "0"; it stays 0.9 m/, linked: /fall_height=0.9$/,
  });
  assert.ok(low >= high + 5, `θ_HT on level ground: ${low} of 20 with a fall below 0.7 m, ${high} below 0.9 m`);
  // Later tests on this origin keep docs/model.md's fall height.
  await setNumber(page, "fall-height", 0.7);
  assert.deepEqual(errors, []);
  await page.close();
});

// The thigh limit (none on opening) reaches the test task, which counts what the CLI's
// --fall-thigh-angle counts: the windmill θ of docs/ablations.md §5.13 walks without it and
// falls with it. The link carries it; 0 is refused; an empty field is none again.
test("http: the thigh limit ends the windmill's trials where the CLI's --fall-thigh-angle does", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setUpTest(page, "ht");
  const windmill = [-30, 29, 0.24, 2.15, 0.03, 0.25, 0.08, 4.14];
  await page.setInputFiles("#load-theta", { name: "windmill.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify({ theta: [...windmill, 0.01] })) });
  await page.waitForFunction(() => window.cpgBiped.settings().theta[0] === -30);
  assert.equal(await page.evaluate(() => window.cpgBiped.settings().fallThighAngle), null);
  const [free, limited] = await fieldAgainstCli(page, {
    id: "fall-thigh-angle", key: "fallThighAngle", opening: "", value: 1.5, option: "--fall-thigh-angle", args: [],
    refused: 0, message: /^thigh limit: enter an angle above 0 rad, or nothing for none, got "0"; it stays 1.5 rad/,
    linked: /fall_height=0.7&fall_thigh_angle=1.5$/, theta: windmill.join(","),
  });
  assert.ok(free >= 3 && limited === 0, `the windmill walks ${free} of 20 without the limit, ${limited} with it`);
  // The walker falls too, and says why.
  await page.click("#play");
  await page.waitForFunction(() => window.cpgBiped.fallen(), null, { timeout: 10000 });
  assert.match(await page.textContent("#status"), /^fell at t = 0\.\d\d s, a thigh past the limit$/);
  // Empty is none again, and the link leaves it out.
  await setNumber(page, "fall-thigh-angle", "");
  assert.equal(await page.evaluate(() => window.cpgBiped.settings().fallThighAngle), null);
  const link = await page.evaluate(() => { document.getElementById("share").click(); return location.href; });
  assert.doesNotMatch(link, /fall_thigh_angle/);
  assert.deepEqual(errors, []);
  await page.close();
});

// The page's learner is the CLI's: after the same episodes from θ_HT (seed 1), its best
// stretch is train's best.json, and "Use the learnt θ" takes that θ.
test("http: the best stretch of the page's training is train's best.json", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setUpTest(page, "ht");
  await setRange(page, "theta-9", 0.02);
  await page.selectOption("#learner", "default");
  assert.equal(await page.inputValue("#best-window"), "1000");
  await setNumber(page, "best-window", 0);
  await page.click("#train-toggle");
  assert.match(await page.textContent("#error"), /^best stretch: enter a whole number of episodes/);
  assert.equal(await page.textContent("#train-toggle"), "Start training");
  await page.fill("#best-window", "20");
  await page.click("#train-toggle");
  await page.waitForFunction(() => Number(document.getElementById("episodes").textContent) >= 60, null, { timeout: 60000 });
  await page.click("#train-toggle");
  // Batches already running when Stop was clicked still arrive: wait for the count to settle.
  let episodes = -1;
  for (let now = await num(page, "episodes"); now !== episodes; now = await num(page, "episodes")) {
    episodes = now;
    await page.waitForTimeout(700);
  }
  const dir = fs.mkdtempSync(path.join(ROOT, "target", "tmp-page-best-"));
  execFileSync(path.join(ROOT, "target", "release", "cpg-biped"),
    ["train", "--learner", "default", "--from", "ht", "--variance", "0.02", "--seed", "1", "--episodes", String(episodes), "--best-window", "20", "--out", dir, "--quiet"]);
  const best = JSON.parse(fs.readFileSync(path.join(dir, "best.json"), "utf8"));
  fs.rmSync(dir, { recursive: true });
  assert.equal(await page.textContent("#best-info"),
    `episodes ${best.episode - 19}–${best.episode}: ${best.cost_per_step.toFixed(4)} per step, ${best.mean_steps_to_failure.toFixed(0)} steps to failure`);
  assert.equal(await page.isDisabled("#use-best"), false);
  await page.click("#use-best");
  const theta = await page.evaluate(() => window.cpgBiped.settings().theta);
  theta.forEach((v, i) => assert.ok(Math.abs(v - best.theta[i]) < 1e-9, `θ${i + 1}: page ${v}, best.json ${best.theta[i]}`));
  assert.notDeepEqual(theta.slice(0, 8), [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5]);
  await setNumber(page, "best-window", 1000);
  assert.deepEqual(errors, []);
  await page.close();
});

// The learner choice reaches the worker's learner, its checkpoint keeps it, and loading a
// checkpoint shows its hyper-parameters in the choice.
test("http: the learner choice reaches the learner and its checkpoint", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await page.selectOption("#preset", "ht");
  await page.selectOption("#learner", "averaged-td");
  await page.click("#train-toggle");
  await page.waitForFunction(() => Number(document.getElementById("episodes").textContent) >= 20, null, { timeout: 60000 });
  await page.click("#train-toggle");
  // "averaged-td" trains only the critic for its first 4,000 episodes, with θ9 held at 0.1.
  const theta = await page.evaluate(() => window.cpgBiped.settings().theta);
  assert.deepEqual(theta, [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5, 0.1]);
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#save-checkpoint")]);
  const checkpoint = JSON.parse(fs.readFileSync(await download.path(), "utf8"));
  assert.equal(checkpoint.learner.critic_averaging_episodes, 4000);
  assert.ok(checkpoint.state.episodes >= 20 && checkpoint.state.critic.some((r) => r !== 0));
  // Loading shows the checkpoint's learner: its preset, or "the checkpoint's" for others.
  await page.selectOption("#learner", "default");
  await page.setInputFiles("#load-checkpoint", { name: "a.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(checkpoint)) });
  await page.waitForFunction(() => document.getElementById("learner").value === "averaged-td");
  checkpoint.learner.actor_rate = 2e-5;
  await page.setInputFiles("#load-checkpoint", { name: "b.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(checkpoint)) });
  await page.waitForFunction(() => document.getElementById("learner").value === "checkpoint");
  // A new learner with the checkpoint's hyper-parameters (θ changed, so a fresh one starts).
  await page.selectOption("#preset", "rl");
  await page.click("#train-toggle");
  await page.waitForFunction(() => Number(document.getElementById("episodes").textContent) >= 5, null, { timeout: 60000 });
  await page.click("#train-toggle");
  assert.deepEqual((await page.evaluate(() => window.cpgBiped.settings().theta)).slice(0, 8), [0.72, 0.73, 4.5, 1.3, 0.58, 3.7, 5.3, 2.3]);
  await page.selectOption("#learner", "cma-es"); // later runs on this origin start from the default
  // A preset chosen right after stopping stays: episodes the worker finished after the stop
  // reach the curves but do not overwrite the user's θ.
  await page.click("#train-toggle");
  await page.waitForFunction(() => Number(document.getElementById("episodes").textContent) >= 10, null, { timeout: 60000 });
  await page.evaluate(() => {
    document.getElementById("train-toggle").click();
    const preset = document.getElementById("preset");
    preset.value = "rl-flat";
    preset.dispatchEvent(new Event("change"));
  });
  await page.waitForTimeout(1000);
  assert.deepEqual((await page.evaluate(() => window.cpgBiped.settings().theta)).slice(0, 8), [1.46, 0.96, 1.39, 1.49, 2.73, 1.33, 2.72, 1.23]);
  assert.deepEqual(errors, []);
  await page.close();
});

// A θ file of the CLI (train's best.json) keeps the model it was trained in: loading it sets
// the page's controls to that model, or, for one the page cannot make, loads θ and says so; a
// broken model changes nothing.
test("http: a θ file from the CLI brings its model, or says the page cannot", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setUpTest(page, "ht");
  const cliBest = (...args) => {
    const dir = fs.mkdtempSync(path.join(ROOT, "target", "tmp-page-best-model-"));
    execFileSync(path.join(ROOT, "target", "release", "cpg-biped"),
      ["train", "--learner", "default", "--from", "ht", "--episodes", "3", "--best-window", "2", "--seed", "1", "--out", dir, "--quiet", ...args]);
    const text = fs.readFileSync(path.join(dir, "best.json"), "utf8");
    fs.rmSync(dir, { recursive: true });
    return text;
  };
  const load = (name, text) => page.setInputFiles("#load-theta", { name, mimeType: "application/json", buffer: Buffer.from(text) });
  const best = cliBest("--slope", "2.9", "--leg-offsets=-0.04,0.02", "--fall-height", "0.8", "--fall-thigh-angle", "1.4", "--u0", "6");
  await load("best.json", best);
  await page.waitForFunction(() => window.cpgBiped.settings().posture === "custom");
  const shown = await page.evaluate(() => window.cpgBiped.settings());
  assert.deepEqual(shown.theta, JSON.parse(best).theta);
  assert.deepEqual([shown.slope, shown.u0, shown.legOffsets, shown.fallHeight, shown.fallThighAngle], [2.9, 6, [-0.04, 0.02], 0.8, 1.4]);
  assert.equal(await page.inputValue("#fall-thigh-angle"), "1.4");
  assert.equal(await page.inputValue("#offset-right"), "-0.04");
  assert.equal(await page.isHidden("#error"), true);
  // The walker starts from the file's posture: its hip height, bit for bit.
  assert.equal(await page.evaluate(() => window.cpgBiped.physical()[1]), JSON.parse(best).model.posture.hip_height);
  // A model the page cannot make: θ is loaded, the controls stay, a message says why.
  const steep = JSON.parse(cliBest("--slope", "8"));
  steep.theta[0] = 1.25;
  await load("steep.json", JSON.stringify(steep));
  await page.waitForFunction(() => window.cpgBiped.settings().theta[0] === 1.25);
  assert.match(await page.textContent("#error"), /θ file comes from a model the page has no controls for/);
  const { theta: _t, ...kept } = await page.evaluate(() => window.cpgBiped.settings());
  const { theta: _s, ...before } = shown;
  assert.deepEqual(kept, before);
  // A broken model is refused by name, and nothing changes.
  steep.model.fall.min_hip_height = -1;
  steep.theta[0] = 1.75;
  await load("broken.json", JSON.stringify(steep));
  await page.waitForFunction(() => /broken\.json: model:.*fall\.min_hip_height.*nothing was changed/.test(document.getElementById("error").textContent));
  assert.equal(await page.evaluate(() => window.cpgBiped.settings().theta[0]), 1.25);
  // Later tests on this origin start from level ground, Taga's posture, u0 and fall.
  await setRange(page, "slope", 0);
  await setRange(page, "u0", 5.5);
  await page.selectOption("#posture", "taga");
  await setNumber(page, "fall-height", 0.7);
  await setNumber(page, "fall-thigh-angle", "");
  assert.deepEqual(errors, []);
  await page.close();
});

// The shipped walkers (thetas/) load with "Load θ" and walk 20 s of model time.
test("http: the shipped walkers load and walk", async () => {
  const { page, errors } = await open(browser.context, server.url);
  const files = fs.readdirSync(path.join(ROOT, "thetas")).filter((f) => f.endsWith(".json"));
  assert.ok(files.length >= 2, `thetas/ holds ${files}`);
  for (const name of files) {
    const text = fs.readFileSync(path.join(ROOT, "thetas", name), "utf8");
    const file = JSON.parse(text);
    await page.setInputFiles("#load-theta", { name, mimeType: "application/json", buffer: Buffer.from(text) });
    await page.waitForFunction((t) => window.cpgBiped.settings().theta[0] === t, file.theta[0]);
    assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings().theta), file.theta, name);
    assert.equal(await page.isHidden("#error"), true, `${name}: ${await page.textContent("#error")}`);
    await runModelTime(page, 20);
    assert.equal(await page.evaluate(() => window.cpgBiped.fallen()), false, `${name} fell`);
    assert.ok((await num(page, "distance")) > 6, `${name} did not walk forward`);
    // The preset list holds it too, model and all.
    const stem = name.replace(/\.json$/, "");
    await setUpTest(page, "zero", file.model.terrain.kind === "slope" ? -2.9 : 2.9);
    await page.selectOption("#preset", stem);
    assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings().theta), file.theta, `preset ${stem}`);
    assert.equal(await page.evaluate(() => window.cpgBiped.settings().slope), file.model.terrain.degrees ?? 0, `preset ${stem}'s slope`);
    assert.equal(await page.inputValue("#preset"), stem);
    await page.click("#reset");
    await runModelTime(page, 20);
    assert.equal(await page.evaluate(() => window.cpgBiped.fallen()), false, `preset ${stem} fell`);
  }
  // Later tests on this origin start from level ground.
  await setRange(page, "slope", 0);
  assert.deepEqual(errors, []);
  await page.close();
});

// A checkpoint trains on its own model. Loading one the CLI trained on a slope the page can
// make sets the page's controls and walker to it; for one it cannot make, a message says so and
// the controls stay.
test("http: a loaded checkpoint shows its slope and posture, or says the page cannot", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setRange(page, "slope", 0);
  await page.selectOption("#posture", "taga");
  await page.selectOption("#slope-form", "profile");
  const cliCheckpoint = (...args) => {
    const dir = fs.mkdtempSync(path.join(ROOT, "target", "tmp-page-checkpoint-"));
    execFileSync(path.join(ROOT, "target", "release", "cpg-biped"),
      ["train", "--learner", "default", "--from", "ht", "--episodes", "3", "--seed", "1", "--out", dir, "--quiet", ...args]);
    const text = fs.readFileSync(path.join(dir, "checkpoint.json"), "utf8");
    fs.rmSync(dir, { recursive: true });
    return text;
  };
  const load = (name, text) => page.setInputFiles("#load-checkpoint", { name, mimeType: "application/json", buffer: Buffer.from(text) });

  const incline = cliCheckpoint("--slope", "2.9", "--incline", "--angles-from", "gravity", "--leg-offsets=-0.08,-0.04");
  await load("incline.json", incline);
  await page.waitForFunction(() => window.cpgBiped.settings().slope === 2.9);
  const shown = await page.evaluate(() => window.cpgBiped.settings());
  assert.deepEqual([shown.incline, shown.anglesFrom, shown.posture], [true, "gravity", "turned"]);
  assert.equal(await page.inputValue("#slope-form"), "incline-gravity");
  assert.equal(await page.inputValue("#posture"), "turned");
  assert.equal(await page.inputValue("#slope"), "2.9");
  // The walker starts from the checkpoint's posture: its hip height, bit for bit.
  const hip = await page.evaluate(() => window.cpgBiped.physical()[1]);
  assert.equal(hip, JSON.parse(incline).model.posture.hip_height);
  assert.equal(await page.isHidden("#error"), true);

  // A height-profile slope from another start: the page shows that start too.
  await load("start.json", cliCheckpoint("--slope", "-5.7", "--slope-start", "2", "--fall-height", "0.8", "--fall-thigh-angle", "1.4"));
  await page.waitForFunction(() => window.cpgBiped.settings().slope === -5.7);
  const started = await page.evaluate(() => window.cpgBiped.settings());
  assert.deepEqual([started.incline, started.slopeStart, started.posture, started.fallHeight, started.fallThighAngle], [false, 2, "taga", 0.8, 1.4]);
  assert.equal(await page.inputValue("#fall-thigh-angle"), "1.4");
  assert.equal(await page.inputValue("#slope-form"), "profile");
  assert.equal(await page.inputValue("#slope-start"), "2");
  assert.equal(await page.inputValue("#fall-height"), "0.8");
  assert.equal(await page.isHidden("#error"), true);

  // Legs turned by other offsets: the page's custom posture, with the walker's hip bit for bit.
  const legs = cliCheckpoint("--slope", "2.9", "--leg-offsets=-0.04,0.02");
  await load("legs.json", legs);
  await page.waitForFunction(() => window.cpgBiped.settings().posture === "custom");
  assert.equal(await page.isHidden("#custom-offsets"), false);
  // The offsets as given, not their angles' differences (-0.040000000000000036).
  assert.equal(await page.inputValue("#offset-right"), "-0.04");
  assert.equal(await page.inputValue("#offset-left"), "0.02");
  assert.equal(await page.evaluate(() => window.cpgBiped.physical()[1]), JSON.parse(legs).model.posture.hip_height);
  const later = await page.evaluate(() => window.cpgBiped.settings());
  assert.equal(later.slope, 2.9);
  assert.equal(later.fallThighAngle, null, "a checkpoint without the thigh limit has none");
  assert.equal(await page.isHidden("#error"), true);

  await load("elsewhere.json", cliCheckpoint("--slope", "8"));
  await page.waitForSelector("#error:not([hidden])");
  assert.match(await page.textContent("#error"), /no controls for.*the learner keeps it/);
  // θ is the checkpoint's; the model controls are unchanged.
  const { theta: _theta, learner: _learner, ...kept } = await page.evaluate(() => window.cpgBiped.settings());
  const { theta: _shownTheta, learner: _shownLearner, ...before } = later;
  assert.deepEqual(kept, before);
  assert.equal(await page.inputValue("#slope-form"), "profile");

  assert.equal(await page.inputValue("#posture"), "custom");
  // Later tests on this origin start from level ground and Taga's posture and slope start.
  await setRange(page, "slope", 0);
  await setNumber(page, "slope-start", 0.5);
  await page.selectOption("#posture", "taga");
  await page.selectOption("#slope-form", "profile");
  assert.deepEqual(errors, []);
  await page.close();
});

/** The first row from the top (below the text line) that is not sky, in each canvas column:
 * the ground's surface where no figure is drawn. */
const groundRows = (page, columns) => page.evaluate((columns) => {
  const c = document.getElementById("scene");
  const ctx = c.getContext("2d");
  return columns.map((x) => {
    const d = ctx.getImageData(x, 0, 1, c.height).data;
    for (let y = 40; y < c.height; y++) {
      if (Math.abs(d[4 * y] - 0xee) + Math.abs(d[4 * y + 1] - 0xf3) + Math.abs(d[4 * y + 2] - 0xfb) > 30) return y;
    }
    return null;
  });
}, columns);

// The slope made by tilting gravity reaches the walker and the test task, which counts what
// the CLI's --incline counts, and the drawing is turned by the slope angle. On a height
// profile the camera follows the ground, so a long slope stays on the canvas.
test("http: tilted gravity turns the drawing and matches the CLI's --incline; the camera follows a slope", async () => {
  const { page, errors } = await open(browser.context, server.url);
  const slope = Math.tan(5.7 * Math.PI / 180);
  const near = (got, want, what) => assert.ok(got !== null && Math.abs(got - want) <= 4, `${what}: ground at row ${got}, expected ${want.toFixed(1)}`);
  await page.selectOption("#preset", "rl-slope");
  await setRange(page, "theta-9", 0.01);
  await page.selectOption("#posture", "turned");
  await setRange(page, "slope", 5.7);
  await page.selectOption("#slope-form", "incline");
  assert.equal(await page.evaluate(() => window.cpgBiped.settings().incline), true);
  // The hip is drawn at column 432 over the ground at row 310; the incline is a straight line
  // rising to the right by tan 5.7°.
  const [left, mid, right] = await groundRows(page, [20, 200, 940]);
  near(mid, left - 180 * slope, "incline, column 200");
  near(right, left - 920 * slope, "incline, column 940");
  near(right, 310 - 508 * slope, "incline, column 940 from the hip");

  await page.fill("#trials", "20");
  const count = await pageTestTask(page);
  const cli = cliTestTask("rl-slope", ["--slope", "5.7", "--incline", "--leg-offsets=-0.08,-0.04"]);
  assert.equal(count, cli, "5.7° incline: page and CLI differ");
  assert.ok(count > 0, "θ_RL^slope climbed the 5.7° incline in none of 20 trials"); // 0 on the profile
  assert.match(await page.evaluate(() => { document.getElementById("share").click(); return location.hash; }), /incline=1&angles_from=slope-normal/);

  // Read from gravity's vertical, the incline counts what the CLI's --angles-from gravity
  // counts. On 2.9° the two readings differ (θ_RL^slope climbs in 1 and 16 of these 20), so
  // a page that dropped the choice would fail here.
  await page.selectOption("#slope-form", "incline-gravity");
  await setRange(page, "slope", 2.9);
  assert.deepEqual(await page.evaluate(() => [window.cpgBiped.settings().incline, window.cpgBiped.settings().anglesFrom]), [true, "gravity"]);
  const fromGravity = await pageTestTask(page);
  const incline29 = ["--slope", "2.9", "--incline", "--leg-offsets=-0.08,-0.04"];
  assert.equal(fromGravity, cliTestTask("rl-slope", [...incline29, "--angles-from", "gravity"]),
    "2.9° incline read from gravity: page and CLI differ");
  const cliNormal = cliTestTask("rl-slope", incline29);
  assert.ok(fromGravity < cliNormal, `2.9° incline: ${fromGravity} of 20 read from gravity, ${cliNormal} from the normal`);
  assert.match(await page.evaluate(() => { document.getElementById("share").click(); return location.hash; }), /incline=1&angles_from=gravity/);
  await setRange(page, "slope", 5.7);

  // The height profile: level up to x = 0.5 m, then rising.
  await page.selectOption("#slope-form", "profile");
  const [flatLeft, flatMid, rising] = await groundRows(page, [20, 200, 940]);
  assert.equal(flatLeft, flatMid, "the profile is level behind the start");
  near(rising, flatLeft - ((940 - 432) / 170 - 0.5) * 170 * slope, "profile, column 940");

  // 5 s down the −5.7° profile (about 6 m, 0.6 m down): the ground under the hip stays at
  // row 310, falling to the right.
  await setRange(page, "slope", -5.7);
  await runModelTime(page, 5);
  assert.equal(await page.evaluate(() => window.cpgBiped.fallen()), false, "θ_RL^slope fell on the −5.7° profile");
  assert.ok(await num(page, "distance") > 4);
  const [ahead, further] = await groundRows(page, [600, 800]);
  near(ahead, 310 + 168 * slope, "down-slope, column 600");
  near(further, 310 + 368 * slope, "down-slope, column 800");

  await setRange(page, "slope", 0);
  assert.deepEqual(errors, []);
  await page.close();
});

// A seed gives the same run with 1 and with 2 walk workers: with 1, the whole run is the
// CLI's, to the same θ (2 workers learn it in the "Learn to walk" tests); with 2 its first
// generations are the same records.
test("http: a seed gives the same θ with 1 and with 2 workers", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setUpTest(page, "ht");
  await setNumber(page, "seed", 1);
  const cli = cliLearnt(["--from", "zero", "--seed", "1"]);
  await setNumber(page, "workers", 1);
  await page.click("#learn");
  await learnt(page);
  assert.equal(await page.evaluate(() => window.cpgBiped.workers()), 1);
  const one = await page.evaluate(() => window.cpgBiped.learningRows());
  assertRowsMatch(one, cli.rows, "1 worker");
  assert.equal(one.length, cli.rows.length);
  assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings().theta), cli.best.theta);
  await setNumber(page, "workers", 2);
  await page.click("#learn");
  await page.waitForFunction(() => window.cpgBiped.learningRows().length >= 12, null, { timeout: 120000 });
  await page.click("#train-toggle");
  assert.equal(await page.evaluate(() => window.cpgBiped.workers()), 2);
  const two = (await page.evaluate(() => window.cpgBiped.learningRows())).slice(0, 12);
  assert.deepEqual(two, one.slice(0, 12));
  await setNumber(page, "workers", 0);
  await page.click("#learn");
  assert.match(await page.textContent("#error"), /^workers: enter a whole number from 1 to 64, got "0"/);
  assert.equal(await page.textContent("#train-toggle"), "Start training");
  await setNumber(page, "workers", 2);
  assert.deepEqual(errors, []);
  await page.close();
});

// A CMA-ES checkpoint goes both ways: the page continues the CLI's run, and `train --resume`
// continues the page's, each as the uninterrupted run goes on.
test("http: a CMA-ES checkpoint goes from the CLI to the page and back", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setUpTest(page, "ht");
  const cpg = path.join(ROOT, "target", "release", "cpg-biped");
  const whole = cliLearnt(["--from", "zero", "--seed", "1"]).rows;
  const after = (episodes) => whole.slice(whole.findIndex((r) => r.episode > episodes));
  const cliDir = fs.mkdtempSync(path.join(ROOT, "target", "tmp-page-cma-"));
  execFileSync(cpg, ["train", "--learner", "cma-es", "--from", "zero", "--seed", "1", "--episodes", "100", "--out", cliDir, "--quiet"]);
  const text = fs.readFileSync(path.join(cliDir, "checkpoint.json"), "utf8");
  const episodes = JSON.parse(text).state.episodes;
  await page.setInputFiles("#load-checkpoint", { name: "cli.json", mimeType: "application/json", buffer: Buffer.from(text) });
  await page.waitForFunction((n) => Number(document.getElementById("episodes").textContent) === n, episodes);
  assert.equal(await page.inputValue("#learner"), "cma-es");
  await page.click("#train-toggle");
  await page.waitForFunction(() => window.cpgBiped.learningRows().length >= 4, null, { timeout: 60000 });
  await page.click("#train-toggle");
  assertRowsMatch(await page.evaluate(() => window.cpgBiped.learningRows()), after(episodes), "the page from the CLI's checkpoint");
  // The file as the page saved it (JSON.parse would round its 64-bit generator state).
  const savedText = fs.readFileSync(await downloadBy(page, "#save-checkpoint", null), "utf8");
  const saved = JSON.parse(savedText);
  const pageDir = fs.mkdtempSync(path.join(ROOT, "target", "tmp-page-cma-"));
  fs.writeFileSync(path.join(pageDir, "checkpoint.json"), savedText);
  execFileSync(cpg, ["train", "--resume", pageDir, "--episodes", String(saved.state.episodes + 100), "--quiet"]);
  assertRowsMatch(curveRows(pageDir), after(saved.state.episodes), "train --resume of the page's checkpoint");
  for (const dir of [cliDir, pageDir]) fs.rmSync(dir, { recursive: true });
  assert.deepEqual(errors, []);
  await page.close();
});

// On a slope as on level ground: CMA-ES from θ_HT learns to climb 5.7°, as train does.
test("http: CMA-ES from θ_HT learns train's θ for the 5.7° up-slope, which climbs it", async () => {
  const { page, errors } = await open(browser.context, server.url);
  await setUpTest(page, "ht", 5.7);
  await page.selectOption("#learner", "cma-es");
  await setNumber(page, "seed", 1);
  await page.click("#train-toggle");
  await learnt(page);
  const cli = cliLearnt(["--from", "ht", "--slope", "5.7", "--seed", "1"]);
  assertRowsMatch(await page.evaluate(() => window.cpgBiped.learningRows()), cli.rows, "slope");
  assert.deepEqual(await page.evaluate(() => window.cpgBiped.settings().theta), cli.best.theta);
  await pause(page);
  await page.click("#reset");
  await runModelTime(page, 20);
  assert.equal(await page.evaluate(() => window.cpgBiped.fallen()), false, "the learnt θ fell on the slope");
  assert.ok((await num(page, "distance")) > 10);
  await setRange(page, "slope", 0); // later tests on this origin start from level ground
  assert.deepEqual(errors, []);
  await page.close();
});

// One θ file and one set of model options, given to the CLI, Python and the page's wasm, make
// the same model and the same first 100 control steps (the policy's mean: θ9 = 0).
test("http: one θ file and one set of options walk alike in the CLI, Python and the page", async () => {
  const { page, errors } = await open(browser.context, server.url);
  const file = path.join(ROOT, "thetas", "cma-es-zero.json");
  const options = { u0: 5.8, terrain: "rough:0.02", leg_offsets: [-0.08, -0.04], fall_height: 0.6 };
  const dir = fs.mkdtempSync(path.join(ROOT, "target", "tmp-three-roads-"));
  const csv = path.join(dir, "walk.csv");
  const cli = JSON.parse(execFileSync(path.join(ROOT, "target", "release", "cpg-biped"),
    ["simulate", "--theta", file, "--variance", "0", "--u0", "5.8", "--terrain", "rough:0.02",
      "--leg-offsets=-0.08,-0.04", "--fall-height", "0.6", "--duration", "1", "--csv", csv, "--json", "--other-model"]));
  const cliRows = fs.readFileSync(csv, "utf8").trim().split("\n").slice(1)
    .map((line) => line.split(",").slice(0, 13).map(Number));
  const script = `
import json, sys, cpg_biped
theta = list(cpg_biped.load_theta(sys.argv[1])["theta"][:8]) + [0.0]
sim = cpg_biped.Simulation(**json.loads(sys.argv[2]))
rows = []
for _ in range(100):
    sim.step(cpg_biped.policy_mean(theta, sim.feedback()))
    rows.append([sim.time()] + list(sim.physical()))
print(json.dumps({"model": json.loads(sim.model_json()), "rows": rows}))`;
  const python = JSON.parse(execFileSync(path.join(ROOT, "tests", ".venv", "bin", "python"),
    ["-c", script, file, JSON.stringify(options)]));
  const theta = JSON.parse(fs.readFileSync(file, "utf8")).theta.slice(0, 8).concat([0]);
  const wasm = await page.evaluate(({ theta, model }) => {
    const walker = new wasm_bindgen.Walker(new Float64Array(theta), model, 0, false);
    const rows = [];
    for (let i = 0; i < 100; i++) {
      walker.step(1);
      rows.push([walker.time(), ...walker.physical()]);
    }
    return { model: JSON.parse(wasm_bindgen.modelParams(model)), rows };
  }, { theta, model: JSON.stringify(options) });
  assert.deepEqual(python.model, cli.model, "Python's model is the CLI's");
  assert.deepEqual(wasm.model, cli.model, "the page's model is the CLI's");
  assert.deepEqual(wasm.rows, python.rows, "the page's steps are Python's, bit for bit");
  assert.equal(cliRows.length, 100);
  for (let k = 0; k < 100; k++) {
    for (let j = 0; j < 13; j++) {
      // The CSV prints 9 decimals.
      assert.ok(Math.abs(cliRows[k][j] - python.rows[k][j]) < 1e-8, `step ${k + 1}, column ${j}: ${cliRows[k][j]} against ${python.rows[k][j]}`);
    }
  }
  fs.rmSync(dir, { recursive: true });
  assert.deepEqual(errors, []);
  await page.close();
});
