// The page's scripts check their own order (web/js/base.js's PAGE_SCRIPTS): run in a bare
// context, they load in that order, and one out of it refuses to load, naming what should be
// where; index.html loads them in that order.
import { test } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import vm from "node:vm";
import { WEB } from "./browser.mjs";

const source = (name) => fs.readFileSync(path.join(WEB, "js", `${name}.js`), "utf8");
/** A context with base.js run in it: the top-level names the scripts share. */
function withBase() {
  const context = vm.createContext({ console });
  vm.runInContext(source("base"), context);
  return context;
}
// Arrays of the context, as this realm's.
const valueIn = (context, expression) => JSON.parse(vm.runInContext(`JSON.stringify(${expression})`, context));

test("the scripts load in PAGE_SCRIPTS' order, and index.html loads them so", () => {
  const context = withBase();
  const order = valueIn(context, "PAGE_SCRIPTS");
  assert.equal(order[0], "base");
  assert.equal(order.at(-1), "main");
  // Every script but main only defines at load; main starts the page, which needs a browser.
  for (const name of order.slice(1, -1)) vm.runInContext(source(name), context);
  assert.deepEqual(valueIn(context, "loadedScripts"), order.slice(0, -1));
  const tags = [...fs.readFileSync(path.join(WEB, "index.html"), "utf8").matchAll(/<script src="js\/([a-z]+)\.js">/g)].map((m) => m[1]);
  assert.deepEqual(tags, order);
});

test("a script out of order refuses to load and says where it belongs", () => {
  const context = withBase();
  assert.throws(() => vm.runInContext(source("view"), context), /js\/view\.js loaded where js\/settings\.js should be/);
  // The page's state is one object, shared by every script.
  assert.equal(typeof vm.runInContext("page.settings.theta.length", context), "number");
});
