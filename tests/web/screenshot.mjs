// Tool (not a test): the README's picture of the page, docs/screenshot.png.
// `node tests/web/screenshot.mjs` after scripts/build-web.sh. θ_RL^slope from the turned start
// walks up the 5.7° slope made by tilting gravity (drawn turned), after a short training run
// from it and a 20-trial test task on that slope.
import path from "node:path";
import { launch, open, serve, ROOT } from "./browser.mjs";

const OUT = process.argv[2] || path.join(ROOT, "docs", "screenshot.png");

const browser = await launch();
const server = await serve();
try {
  const { page, errors } = await open(browser.context, server.url);
  const setRange = (id, value) => page.$eval("#" + id, (el, v) => { el.value = String(v); el.dispatchEvent(new Event("input")); }, value);
  await page.selectOption("#preset", "rl-slope");
  await setRange("theta-9", 0.01);
  await page.selectOption("#posture", "turned");
  await page.selectOption("#slope-form", "incline");
  await setRange("slope", 5.7);
  // Train a little from θ_RL^slope, then put θ back so that the walker is the paper's.
  await page.click("#train-toggle");
  await page.waitForFunction(() => Number(document.getElementById("episodes").textContent) >= 150, null, { timeout: 120000 });
  await page.click("#train-toggle");
  await setRange("theta-9", 0.01);
  await page.selectOption("#preset", "rl-slope"); // keeps θ9
  await page.click("#test");
  await page.waitForFunction(() => /of 20 walked/.test(document.getElementById("test-result").textContent), null, { timeout: 120000 });
  await page.click("#play");
  await page.waitForFunction(() => window.cpgBiped.walkerTime() >= 4 || window.cpgBiped.fallen(), null, { timeout: 60000 });
  await page.click("#play");
  if (await page.evaluate(() => window.cpgBiped.fallen())) throw new Error("the walker fell before the picture");
  await page.screenshot({ path: OUT, fullPage: true });
  if (errors.length) throw new Error("console errors: " + errors.join("; "));
  console.log(`wrote ${OUT}`);
} finally {
  await server.close();
  await browser.close();
}
