// Tool (not a test): the README's picture of the page, docs/screenshot.png.
// `node tests/web/screenshot.mjs` after scripts/build-web.sh. A learning run in progress:
// "Learn to walk" (CMA-ES from θ = 0, seed 1) a few hundred episodes in, the canvas playing the
// best walker found so far, the curve of the best walk beside the sliders.
import path from "node:path";
import { launch, open, serve, ROOT } from "./browser.mjs";

const OUT = process.argv[2] || path.join(ROOT, "docs", "screenshot.png");

const browser = await launch();
const server = await serve();
try {
  const { page, errors } = await open(browser.context, server.url);
  await page.selectOption("#posture", "taga");
  await page.fill("#seed", "1");
  await page.click("#learn");
  await page.waitForFunction(() => Number(document.getElementById("episodes").textContent) >= 500, null, { timeout: 120000 });
  // The best walker so far a few seconds into its walk, its trail behind it.
  await page.waitForFunction(() => window.cpgBiped.walkerTime() >= 3 && !window.cpgBiped.fallen(), null, { timeout: 60000 });
  await page.screenshot({ path: OUT, fullPage: true });
  await page.click("#train-toggle");
  if (errors.length) throw new Error("console errors: " + errors.join("; "));
  console.log(`wrote ${OUT}`);
} finally {
  await server.close();
  await browser.close();
}
