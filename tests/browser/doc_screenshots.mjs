// The interactive screenshots of docs/plotting.md (the still ones are `lever ... --png`):
//   node tests/browser/doc_screenshots.mjs VOLT_PLOT.html REPORT.html OUT_DIR
// a zoom dragged across the Volt's speed chart with the cursor held over it (the read-out), and
// the top of a diagnose report with its residual charts.
import { launch, open } from "./browser.mjs";
import path from "node:path";

const [volt, report, out] = process.argv.slice(2);
const browser = await launch();
{
  const { page } = await open(browser, volt, { width: 1000, height: 760 });
  const box = await page.evaluate(() => {
    const r = window.leverCharts[0].plot.over.getBoundingClientRect();
    return { x: r.left, y: r.top, width: r.width, height: r.height };
  });
  await page.mouse.move(box.x + 0.13 * box.width, box.y + 40);
  await page.mouse.down();
  await page.mouse.move(box.x + 0.25 * box.width, box.y + 40, { steps: 5 });
  await page.mouse.up();
  await page.mouse.move(box.x + 0.52 * box.width, box.y + box.height / 2);
  await page.screenshot({ path: path.join(out, "simulate_zoom_hover.png") });
  await page.close();
}
{
  const { page } = await open(browser, report, { width: 1000, height: 1000 });
  await page.evaluate(() => document.querySelector("h2:nth-of-type(3)").scrollIntoView());
  await page.waitForTimeout(300);
  await page.screenshot({ path: path.join(out, "diagnose_report.png") });
  await page.close();
}
await browser.close();
