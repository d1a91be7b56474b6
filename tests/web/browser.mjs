// Shared helpers: Debian's Chromium and Firefox ESR through playwright-core, and a loopback
// http server.
import { chromium, firefox } from "playwright-core";
import http from "node:http";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../..");
export const WEB = path.join(ROOT, "web");

/** A fresh headless browser: `chromium` (the default) or `firefox`; returns { context,
 * downloads, close }, `downloads` the folder Firefox saves to (null for Chromium). */
export async function launch(kind = "chromium") {
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), `cpg-biped-${kind}-`));
  const downloads = kind === "firefox" ? fs.mkdtempSync(path.join(os.tmpdir(), "cpg-biped-downloads-")) : null;
  const context = kind === "firefox" ? await launchFirefox(userDataDir, downloads) : await launchChromium(userDataDir);
  const close = async () => {
    await context.close();
    for (const dir of [userDataDir, downloads]) if (dir) fs.rmSync(dir, { recursive: true, force: true });
  };
  return { context, downloads, close };
}

/** Clicks `selector` and returns the path of the file the page saved. Firefox ESR's WebDriver
 * BiDi download events carry no download id, which Playwright's download event needs, so for
 * Firefox (`downloads` given) the new file is looked for in its downloads folder. */
export async function downloadBy(page, selector, downloads) {
  if (!downloads) {
    const [download] = await Promise.all([page.waitForEvent("download"), page.click(selector)]);
    return download.path();
  }
  const before = new Set(fs.readdirSync(downloads));
  await page.click(selector);
  for (const t0 = Date.now(); Date.now() - t0 < 10000; await new Promise((r) => setTimeout(r, 50))) {
    const files = fs.readdirSync(downloads);
    const added = files.filter((f) => !before.has(f));
    const done = added.length === 1 && !files.some((f) => f.endsWith(".part"));
    if (done && fs.statSync(path.join(downloads, added[0])).size > 0) return path.join(downloads, added[0]);
  }
  throw new Error(`${selector} saved no file in 10 s`);
}

function launchChromium(userDataDir) {
  return chromium.launchPersistentContext(userDataDir, {
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1280, height: 900 },
    args: [
      "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      "--allow-file-access-from-files",
    ],
  });
}

/** Debian's Firefox ESR over WebDriver BiDi (playwright-core's `moz-firefox` channel, which
 * drives a stock Firefox rather than Playwright's own build). */
function launchFirefox(userDataDir, downloads) {
  return firefox.launchPersistentContext(userDataDir, {
    channel: "moz-firefox",
    downloadsPath: downloads,
    executablePath: process.env.FIREFOX || "/usr/bin/firefox-esr",
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1280, height: 900 },
  });
}

const TYPES = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css", ".json": "application/json" };

/** Serves web/ on 127.0.0.1 (a random port); returns { url, close }. */
export async function serve() {
  const server = http.createServer((req, res) => {
    const rel = decodeURIComponent(new URL(req.url, "http://127.0.0.1").pathname);
    const file = path.join(WEB, rel === "/" ? "index.html" : rel);
    if (!file.startsWith(WEB) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
      res.writeHead(404); res.end("not found"); return;
    }
    res.writeHead(200, { "content-type": TYPES[path.extname(file)] || "application/octet-stream" });
    fs.createReadStream(file).pipe(res);
  });
  await new Promise((r) => server.listen(0, "127.0.0.1", r));
  return { url: `http://127.0.0.1:${server.address().port}/index.html`, close: () => new Promise((r) => server.close(r)) };
}

/** Opens the page and records console errors and page errors. */
export async function open(context, url) {
  const page = await context.newPage();
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.cpgBiped && window.cpgBiped.ready, null, { timeout: 30000 });
  return { page, errors };
}
