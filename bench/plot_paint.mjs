// Time to first paint of lever's HTML pages in headless Debian chromium (playwright-core, web/):
//   node bench/plot_paint.mjs [--runs N] PAGE.html...
// For each page, N fresh loads (new page, cold JavaScript state) and their medians of
//   first-contentful-paint  the browser's paint timing entry,
//   first chart             performance.now() when the first figure is drawn (while the rest loads),
//   charts drawn            performance.now() when the page script has drawn the charts in view,
//   load                    the load event's end,
// all from the start of navigation. A page without lever's chart script (a baseline of the SVG
// era) has no "charts drawn". bench/plot_paint.sh makes the pages the README reports.
import { launch, open } from "../tests/browser/browser.mjs";
import fs from "node:fs";
import path from "node:path";

const args = process.argv.slice(2);
let runs = 5;
if (args[0] === "--runs") runs = Number(args[1]), args.splice(0, 2);
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

const browser = await launch();
console.log("| page | size [MB] | charts | first contentful paint [ms] | first chart [ms] | charts in view drawn [ms] | load [ms] |");
console.log("|---|---:|---:|---:|---:|---:|---:|");
for (const file of args) {
  const paint = [], first = [], drawn = [], load = [];
  let charts = 0;
  for (let r = 0; r < runs; ++r) {
    const { page, errors } = await open(browser, file, undefined, !file.includes("baseline"));
    await page.waitForLoadState("load");
    await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => setTimeout(done, 0))));
    const t = await page.evaluate(() => ({
      fcp: performance.getEntriesByName("first-contentful-paint")[0]?.startTime ?? NaN,
      drawn: window.leverChartsReadyAt ?? NaN,
      first: window.leverFirstChartAt ?? NaN,
      charts: window.leverCharts ? window.leverCharts.length : document.querySelectorAll("svg.plot").length,
      load: performance.getEntriesByType("navigation")[0].loadEventEnd,
    }));
    if (errors.length) throw new Error(file + ": " + errors.join("; "));
    paint.push(t.fcp);
    drawn.push(t.drawn);
    first.push(t.first);
    load.push(t.load);
    charts = t.charts;
    await page.close();
  }
  const mb = (fs.statSync(file).size / 1e6).toFixed(2);
  console.log(`| ${path.basename(file)} | ${mb} | ${charts} | ${median(paint).toFixed(0)} | ${median(first).toFixed(0)} | ${median(drawn).toFixed(0)} | ${median(load).toFixed(0)} |`);
}
await browser.close();
