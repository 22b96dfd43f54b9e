// Headless Debian chromium driven by playwright-core (web/package.json; no browser download):
// opens lever's HTML pages offline, collects console errors, decodes screenshots in the page.
import { createRequire } from "node:module";
import { fileURLToPath } from "node:url";
import path from "node:path";

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, "../../web/package.json"));
const { chromium } = require("playwright-core");

export const flags = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync"];

export async function launch() {
  // playwright-core gives every launch a fresh --user-data-dir of its own.
  return chromium.launch({ executablePath: process.env.LEVER_CHROMIUM || "/usr/bin/chromium", headless: true, args: flags });
}

// Opens file `file` in a new page; `errors` collects console errors and uncaught exceptions, and
// any request leaving the file (the page must need nothing from outside).
export async function open(browser, file, viewport = { width: 1100, height: 900 }, charts = true) {
  const page = await browser.newPage({ viewport });
  const errors = [];
  page.on("console", (m) => m.type() === "error" && errors.push("console: " + m.text()));
  page.on("pageerror", (e) => errors.push("exception: " + e.message));
  page.on("request", (r) => !r.url().startsWith("file:") && !r.url().startsWith("data:") && !r.url().startsWith("blob:") && errors.push("request: " + r.url()));
  await page.goto("file://" + path.resolve(file));
  if (charts) await page.waitForFunction(() => window.leverChartsReady === true);  // not on a page of the SVG era
  return { page, errors };
}

// Pixel statistics of a PNG (a Buffer), decoded by the browser itself: how many pixels are not
// white, and how many are dark in each rectangle of `boxes` ({x, y, width, height}, CSS px of the shot).
export async function pngStats(page, png, boxes = []) {
  return page.evaluate(async ({ b64, boxes }) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width;
    c.height = img.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(img, 0, 0);
    const all = ctx.getImageData(0, 0, c.width, c.height).data;
    let coloured = 0;
    for (let i = 0; i < all.length; i += 4) if (all[i] < 240 || all[i + 1] < 240 || all[i + 2] < 240) ++coloured;
    const dark = boxes.map((b) => {
      const d = ctx.getImageData(b.x, b.y, b.width, b.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] < 300) ++n;
      return n;
    });
    return { width: img.width, height: img.height, coloured: coloured / (all.length / 4), dark };
  }, { b64: png.toString("base64"), boxes });
}
