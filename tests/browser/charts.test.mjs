// lever's HTML charts in headless Chromium (run by ctest: node charts.test.mjs LEVER SAMPLE_REPORT).
// Each page must open offline without a console error; its charts must carry the expected series
// and units; a zoom dragged across one chart moves every chart linked to it; the hover read-out
// shows the sample under the cursor, checked against the signal's closed form; screenshots are
// not blank and have their axis labels drawn; each chart exports a PNG and the CSV of its data.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { launch, open, pngStats } from "./browser.mjs";

const [lever, sampleReport] = process.argv.slice(2);
const dir = fs.mkdtempSync(path.join(os.tmpdir(), "lever-browser-"));
const file = (name) => path.join(dir, name);
const run = (program, args) => execFileSync(program, args, { stdio: ["ignore", "ignore", "pipe"] });

// tests/models/plots_signals.toml: ramp 0 until 1 s, up by 2 over 4 s; sine 1.5 sin(2 pi 0.25 t).
const ramp = (t) => (t < 1 ? 0 : t < 5 ? (2 * (t - 1)) / 4 : 2);
const sine = (t) => 1.5 * Math.sin(2 * Math.PI * 0.25 * t);

let browser;
before(async () => {
  browser = await launch();
  run(lever, ["simulate", "tests/models/plots_signals.toml", "-o", file("signals.csv"), "--plot", file("signals.html")]);
  run(lever, ["simulate", "tests/models/plots_machine.toml", "-o", file("machine.csv"), "--plot", file("machine.html")]);
  run(lever, ["simulate", "tests/models/rc_discharge.toml", "-o", file("rc.mat"), "--plot", file("rc.html")]);
  run(sampleReport, [file("report.html"), "3", "100", "10"]);
});
after(async () => {
  await browser?.close();
  fs.rmSync(dir, { recursive: true, force: true });
});

// What the page's charts are: kind, title, series labels, axis labels, x range. Charts out of
// view are built as they come near it; these build every one (the late ones join their group's range).
const describe = (page) =>
  page.evaluate(() =>
    window.leverCharts.map((c) => c.ensure()).map((c) => ({
      kind: c.kind,
      title: c.spec.title,
      group: c.group || "",
      series: c.plot ? c.plot.series.slice(1).map((s) => s.label) : [],
      axes: c.plot ? c.plot.axes.map((a) => a.label || "") : [],
      x: c.plot ? [c.plot.scales.x.min, c.plot.scales.x.max] : null,
      rows: c.data ? c.data[0].length : 0,
    }))
  );

// The plotting rectangle of line chart k, in page pixels.
const plotBox = (page, k) =>
  page.evaluate((k) => {
    const c = window.leverCharts[k].ensure();
    c.figure.scrollIntoView({ block: "center" });
    const r = c.plot.over.getBoundingClientRect();
    return { x: r.left, y: r.top, width: r.width, height: r.height };
  }, k);

test("simulate --plot: the charts, their series and units, no console error, nothing fetched", async () => {
  const { page, errors } = await open(browser, file("signals.html"));
  const charts = await describe(page);
  assert.deepEqual(charts.map((c) => [c.kind, c.title]), [["lines", "Ramp and sine"], ["lines", "Ramp in percent"], ["bars", "Areas"]]);
  assert.deepEqual(charts[0].series, ["ramp.y", "sine.y"]);
  assert.deepEqual(charts[0].axes, ["time [s]", "ramp.y", "sine.y"]);
  assert.deepEqual(charts[1].series, ["ramp.y [%]"]);
  assert.equal(charts[1].axes[1], "ramp.y [%]");
  assert.equal(charts[0].rows, 10001, "every row of the run is in the page; only the drawing is thinned");
  assert.deepEqual(charts[0].x, [0, 10]);
  // The data are the signals: the ramp in percent is 100 x the ramp, the sine its closed form.
  const sampled = await page.evaluate(() => {
    const [a, b] = window.leverCharts;
    return [0, 1234, 4000, 7777, 10000].map((i) => [a.data[0][i], a.data[1][i], a.data[2][i], b.data[1][i]]);
  });
  for (const [t, r, s, percent] of sampled) {
    assert.ok(Math.abs(r - ramp(t)) < 1e-6, `ramp(${t}) = ${r}`);
    assert.ok(Math.abs(s - sine(t)) < 1e-6, `sine(${t}) = ${s}`);
    assert.ok(Math.abs(percent - 100 * ramp(t)) < 1e-4, `ramp(${t}) in % = ${percent}`);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test("a zoom dragged across one chart sets the same time range on every linked chart; reset restores it", async () => {
  const { page, errors } = await open(browser, file("signals.html"));
  const box = await plotBox(page, 0);
  await page.mouse.move(box.x + 0.2 * box.width, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + 0.5 * box.width, box.y + box.height / 2, { steps: 8 });
  await page.mouse.up();
  const zoomed = await describe(page);
  const [lo, hi] = zoomed[0].x;
  assert.ok(Math.abs(lo - 2) < 0.05 && Math.abs(hi - 5) < 0.05, `zoomed to [${lo}, ${hi}], expected about [2, 5]`);
  assert.deepEqual(zoomed[1].x, zoomed[0].x, "the linked chart follows");
  // The wheel zooms in about the cursor, on both charts again.
  await page.mouse.move(box.x + 0.5 * box.width, box.y + box.height / 2);
  await page.mouse.wheel(0, -100);
  await page.waitForFunction(([l, h]) => window.leverCharts[0].plot.scales.x.max - window.leverCharts[0].plot.scales.x.min < h - l - 1e-9, [lo, hi]);
  const wheeled = await describe(page);
  assert.deepEqual(wheeled[1].x, wheeled[0].x);
  await page.getByRole("button", { name: "Reset zoom" }).first().click();
  const reset = await describe(page);
  assert.deepEqual([reset[0].x, reset[1].x], [[0, 10], [0, 10]]);
  assert.deepEqual(errors, []);
  await page.close();
});

test("the hover read-out shows the sample under the cursor on every linked chart, with units", async () => {
  const { page, errors } = await open(browser, file("signals.html"));
  const box = await plotBox(page, 0);
  const at = await page.evaluate(() => window.leverCharts[0].plot.valToPos(3.0, "x"));
  await page.mouse.move(box.x + at, box.y + box.height / 2);
  const shown = await page.evaluate(() =>
    window.leverCharts.slice(0, 2).map((c) => {
      const i = c.plot.cursor.idx;
      const values = [...c.figure.querySelectorAll(".u-legend .u-series .u-value")].map((e) => e.textContent);
      return { t: i == null ? null : c.data[0][i], values };
    })
  );
  const t = shown[0].t;
  assert.ok(t != null && Math.abs(t - 3) < 0.02, `the cursor at t = ${t}, expected about 3 s`);
  const [time, r, s] = shown[0].values;
  assert.equal(time, String(+t.toPrecision(6)) + " s");
  assert.ok(Math.abs(parseFloat(r) - ramp(t)) < 1e-5, `ramp read-out '${r}' at ${t} s`);
  assert.ok(Math.abs(parseFloat(s) - sine(t)) < 1e-5, `sine read-out '${s}' at ${t} s`);
  // The other chart reads out the same instant, in its own unit.
  assert.equal(shown[1].t, t);
  assert.match(shown[1].values[1], / %$/);
  assert.ok(Math.abs(parseFloat(shown[1].values[1]) - 100 * ramp(t)) < 1e-3, shown[1].values[1]);
  assert.deepEqual(errors, []);
  await page.close();
});

test("a legend entry toggles its series", async () => {
  const { page } = await open(browser, file("signals.html"));
  await page.locator("figure.chart").first().locator(".u-legend .u-series").nth(2).click();
  assert.deepEqual(await page.evaluate(() => window.leverCharts[0].plot.series.map((s) => s.show)), [true, true, false]);
  await page.close();
});

test("a screenshot is not blank and has the axis labels drawn; PNG and CSV export", async () => {
  const { page, errors } = await open(browser, file("signals.html"));
  const box = await plotBox(page, 0);
  const clip = await page.evaluate(() => {
    const r = document.querySelector("figure.chart").getBoundingClientRect();
    return { x: r.left, y: r.top, width: r.width, height: r.height };
  });
  const shot = await page.screenshot({ clip });
  // Left of the plot: the y tick labels and the rotated axis label; under it: the x ticks and "time [s]".
  const left = { x: 0, y: Math.round(box.y - clip.y), width: Math.round(box.x - clip.x) - 2, height: Math.round(box.height) };
  const below = { x: Math.round(box.x - clip.x), y: Math.round(box.y - clip.y + box.height) + 2, width: Math.round(box.width), height: 40 };
  const stats = await pngStats(page, shot, [left, below]);
  assert.ok(stats.coloured > 0.01, `only ${stats.coloured} of the shot is not white`);
  assert.ok(stats.dark[0] > 50 && stats.dark[1] > 50, `dark pixels in the axis margins: ${stats.dark}`);
  // Export: the chart's PNG, and the CSV of every sample.
  const png = await page.evaluate(() => window.leverCharts[0].png());
  assert.match(png, /^data:image\/png;base64,/);
  const exported = await pngStats(page, Buffer.from(png.split(",")[1], "base64"));
  assert.ok(exported.width >= box.width && exported.coloured > 0.01);
  const csv = (await page.evaluate(() => window.leverCharts[0].csv())).trim().split("\n");
  assert.equal(csv[0], "time [s],ramp.y,sine.y");
  assert.equal(csv.length, 10002);
  const [t, r, s] = csv[3001].split(",").map(Number);
  assert.ok(Math.abs(t - 3) < 1e-12 && Math.abs(r - ramp(t)) < 1e-6 && Math.abs(s - sine(t)) < 1e-6, csv[3001]);
  const bars = (await page.evaluate(() => window.leverCharts[2].csv())).trim().split("\n");
  assert.equal(bars[0], "entry,area");
  assert.ok(Math.abs(Number(bars[1].split(",")[1]) - 14) < 1e-6, bars[1]);
  assert.deepEqual(errors, []);
  await page.close();
});

test("the efficiency map reads out the cell under the cursor", async () => {
  const { page, errors } = await open(browser, file("machine.html"));
  const charts = await describe(page);
  assert.deepEqual(charts.map((c) => c.kind), ["map"]);
  // The tile of (100 rad/s, 50 N*m): 5000 W out for 250 W lost, 95.2 %.
  const cell = page.locator('rect.map-cell[data-u1="100"][data-u2="50"]');
  await cell.hover();
  const text = await page.locator("figure.chart .readout").textContent();
  assert.match(text, /efficiency 95\.2 %/);
  assert.match(text, /\[rpm\]/);
  const png = await page.evaluate(() => window.leverCharts[0].png());
  assert.ok((await pngStats(page, Buffer.from(png.split(",")[1], "base64"))).coloured > 0.05);
  assert.deepEqual(errors, []);
  await page.close();
});

test("simulate --plot without [plots]: the states, one panel per unit", async () => {
  const { page, errors } = await open(browser, file("rc.html"));
  const charts = await describe(page);
  assert.deepEqual(charts.map((c) => c.series), [["capacitor.v [V]"]]);
  assert.equal(charts[0].axes[1], "capacitor.v [V]");
  assert.deepEqual(errors, []);
  await page.close();
});

test("lever plot: a MAT result one panel per unit; --png writes a picture with its labels", async () => {
  run(lever, ["plot", file("rc.mat"), "--signals", "capacitor.*,resistor.i", "-o", file("rc_plot.html"), "--png", file("rc_plot.png")]);
  const { page, errors } = await open(browser, file("rc_plot.html"));
  const charts = await describe(page);
  assert.deepEqual(charts.map((c) => c.axes[1]), ["[V]", "[A]"]);
  assert.deepEqual(charts[1].series, ["capacitor.n.i [A]", "capacitor.p.i [A]", "capacitor.i [A]", "resistor.i [A]"]);
  assert.deepEqual(errors, []);
  const png = fs.readFileSync(file("rc_plot.png"));
  const stats = await pngStats(page, png, [{ x: 10, y: 150, width: 60, height: 250 }]);
  assert.equal(stats.width, 1000);
  assert.ok(stats.coloured > 0.02 && stats.dark[0] > 50, JSON.stringify(stats));
  await page.close();
});

test("diagnose report: every recording's panels zoom together, bands drawn, maps hoverable", async () => {
  const { page, errors } = await open(browser, file("report.html"));
  // Charts far below the window wait to be built until they come near it.
  const waiting = await page.evaluate(() => window.leverCharts.filter((c) => c.kind === "lines" && !c.plot).length);
  assert.ok(waiting > 5, `${waiting} charts not built at first`);
  const charts = await describe(page);
  const lines = charts.filter((c) => c.kind === "lines");
  // trip1 and trip2 are fitted on (a residual per signal), trip3 is held out (measured, before, after).
  assert.equal(lines.length, 15);
  assert.deepEqual(lines.filter((c) => c.group === "trip3.csv")[0].series, ["measured [km/h]", "model as written [km/h]", "revised model [km/h]"]);
  assert.equal(lines[0].axes[1], "residual [km/h]");
  assert.equal(lines[0].rows, 1001);
  const first = charts.indexOf(lines[0]);
  const box = await plotBox(page, first);
  await page.mouse.move(box.x + 0.1 * box.width, box.y + 20);
  await page.mouse.down();
  await page.mouse.move(box.x + 0.4 * box.width, box.y + 20, { steps: 5 });
  await page.mouse.up();
  const after = await describe(page);
  const trip1 = after.filter((c) => c.group === "trip1.csv"), trip2 = after.filter((c) => c.group === "trip2.csv");
  assert.equal(trip1.length, 5);
  for (const c of trip1) assert.deepEqual(c.x, trip1[0].x);
  assert.ok(trip1[0].x[1] - trip1[0].x[0] < 40, `zoomed to ${trip1[0].x}`);
  for (const c of trip2) assert.deepEqual(c.x, [0, 100], "another recording keeps its range");
  assert.ok((await describe(page)).some((c) => c.kind === "heat"));
  assert.deepEqual(errors, []);
  await page.close();
});
