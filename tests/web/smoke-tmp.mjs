import { launch, open, serve } from "./browser.mjs";
const kind = process.argv[2] || "chromium";
const b = await launch(kind);
const s = await serve();
const url = process.argv[3] === "file" ? "file:///work/main/web/index.html" : s.url;
const { page, errors } = await open(b.context, url);
console.log("loaded", await page.textContent("#status"));
globalThis.page = page;
if (process.argv[4]) { const f = await import(process.argv[4]); await f.default(page); }
console.log("errors", errors);
await b.close(); await s.close();
