// Loads the web page (build/web) in headless Chromium through playwright-core,
// served from 127.0.0.1 by a small static server of this script, and writes
// what its canvases hold (getImageData, RGB) for tests/test_web_page.cpp:
//   node capture_page.mjs WEB_DIR OUT_DIR FRAME
// OUT_DIR gets {flat,gouraud,phong}.rgb, phong-shininess8.rgb (after the
// shininess slider is moved to 8 by script), gouraud-error-map.rgb (after the
// error-map toggle), sizes.json and page.png (a screenshot after load).
import http from "node:http";
import fs from "node:fs";
import path from "node:path";
import { createRequire } from "node:module";

const [webArg, outDir, frame] = process.argv.slice(2);
const webDir = path.resolve(webArg);
const require = createRequire(import.meta.url);
const { chromium } = require("playwright-core");

const types = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm" };
const server = http.createServer((req, res) => {
  const name = path.normalize(decodeURIComponent(new URL(req.url, "http://x").pathname)).replace(/^\/+/, "") || "index.html";
  const file = path.join(webDir, name);
  if (!file.startsWith(webDir) || !fs.existsSync(file)) { res.writeHead(404); res.end(); return; }
  res.writeHead(200, { "Content-Type": types[path.extname(file)] || "application/octet-stream" });
  fs.createReadStream(file).pipe(res);
});
await new Promise(r => server.listen(0, "127.0.0.1", r));
const url = `http://127.0.0.1:${server.address().port}/index.html?frame=${frame}&play=0`;

const userDir = fs.mkdtempSync(path.join(outDir, "chromium-"));
const browser = await chromium.launchPersistentContext(userDir, {
  executablePath: process.env.SCANSHADE_CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"],
});
const sizes = {};
try {
  const page = browser.pages()[0] || await browser.newPage();
  page.on("pageerror", e => console.error("page error:", e.message));
  await page.goto(url);
  await page.waitForFunction(() => window.scanshadeReady === true, null, { timeout: 30000 });
  await page.screenshot({ path: path.join(outDir, "page.png"), fullPage: true });
  const dump = async (mode, name) => {
    const { w, h, data } = await page.evaluate(m => {
      const c = document.getElementById("canvas-" + m);
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      const rgb = [];
      for (let i = 0; i < d.length; i += 4) rgb.push(d[i], d[i + 1], d[i + 2]);
      return { w: c.width, h: c.height, data: rgb };
    }, mode);
    fs.writeFileSync(path.join(outDir, name + ".rgb"), Buffer.from(data));
    sizes[name] = [w, h];
  };
  for (const m of ["flat", "gouraud", "phong"]) await dump(m, m);
  sizes.times = await page.evaluate(() => ["flat", "gouraud", "phong"].map(m => document.getElementById("ms-" + m).textContent));
  // the shininess slider, moved as a script moves it: value, then an input event
  const drawn = await page.evaluate(() => window.scanshadeDrawn);
  await page.locator("#shininess").fill("8");
  await page.waitForFunction(n => window.scanshadeDrawn > n, drawn);
  await dump("phong", "phong-shininess8");
  await page.locator("#shininess").fill("32");
  const drawn2 = await page.evaluate(() => window.scanshadeDrawn);
  await page.locator("#error-map").check();
  await page.waitForFunction(n => window.scanshadeDrawn > n, drawn2);
  await dump("gouraud", "gouraud-error-map");
  fs.writeFileSync(path.join(outDir, "sizes.json"), JSON.stringify(sizes));
} finally {
  await browser.close();
  server.close();
}
