// The charts of a lever HTML page (plot_page.cpp writes the page, this runs in it).
//
// Time series are uPlot charts built from the JSON in each <figure class="chart lines">: zoom by
// dragging across or with the wheel, pan with shift-drag, double-click or "Reset" for the whole
// range; every chart of one data-group follows the same time range and shows the cursor at the
// same time. The legend reads out every series at the cursor, with its unit, and a click on an
// entry hides or shows its series. The SVG figures (efficiency maps, heat maps, bars) get a
// read-out of the cursor's coordinates and of the cell under it. Every figure saves as PNG and as
// the CSV of its data. uPlot draws paths with at most a few points per pixel column, so a series
// of 10^5 samples costs what its width does; the data themselves stay whole (hover, CSV). A chart
// is built as the parser reaches it when it is near the window, else when scrolled near, so a
// long report opens as fast as its first screen.
(function () {
  "use strict";
  const charts = [];  // {figure, spec, data, plot, group}
  window.leverCharts = charts;
  const groups = new Map();  // group key -> {members: charts sharing a time range, range: {min, max} or null}
  const colours = ["#1c5fa8", "#d4511e", "#2b8a3e", "#8e3ba8", "#b8860b", "#0f7c8c", "#c2185b", "#5d6d7e"];
  const isStatic = () => document.body.classList.contains("static");

  function number(v) {
    if (v == null || !isFinite(v)) return "\u2014";
    const a = Math.abs(v);
    if (a !== 0 && (a >= 1e6 || a < 1e-3)) return v.toExponential(4);
    return String(+v.toPrecision(6));
  }
  const withUnit = (text, unit) => (unit ? (text ? text + " " : "") + "[" + unit + "]" : text);
  const valueText = (v, unit) => (v == null || !isFinite(v) ? "\u2014" : number(v) + (unit ? " " + unit : ""));

  function download(name, url) {
    const a = document.createElement("a");
    a.href = url;
    a.download = name;
    document.body.appendChild(a);
    a.click();
    a.remove();
  }
  const fileName = (title, ext) => (title || "chart").replace(/[^A-Za-z0-9_.-]+/g, "_") + ext;
  const csvField = (s) => (/[",\n]/.test(s) ? '"' + s.replace(/"/g, '""') + '"' : s);
  const csvText = (header, columns) => {
    const rows = [header.map(csvField).join(",")];
    const n = columns.length ? columns[0].length : 0;
    for (let i = 0; i < n; ++i) rows.push(columns.map((c) => (c[i] == null ? "" : String(c[i]))).join(","));
    return rows.join("\n") + "\n";
  };
  const csvUrl = (text) => URL.createObjectURL(new Blob([text], { type: "text/csv" }));

  // ---- time series ----

  function xRange(chart) {
    const x = chart.data[0];
    return { min: x[0], max: x[x.length - 1] };
  }

  // Sets the x range of every chart in the group (the one that moved already has it); a chart
  // not built yet takes the group's range when it is.
  let following = false;
  function follow(chart) {
    if (following || !chart.group) return;
    following = true;
    const { min, max } = chart.plot.scales.x, group = groups.get(chart.group);
    group.range = { min, max };
    for (const other of group.members) if (other !== chart && other.plot) other.plot.setScale("x", { min, max });
    following = false;
  }

  function resetGroup(chart) {
    for (const c of chart.group ? groups.get(chart.group).members : [chart]) c.plot && c.plot.setScale("x", xRange(c));
  }

  // Shaded x ranges (the diagnose report's flagged windows), under the grid and the lines.
  function drawBands(bands) {
    return (u) => {
      if (!bands.length) return;
      const ctx = u.ctx, top = u.bbox.top, height = u.bbox.height;
      const left = u.bbox.left, right = u.bbox.left + u.bbox.width;
      ctx.save();
      ctx.fillStyle = "rgba(242, 177, 52, 0.3)";
      for (const [x0, x1] of bands) {
        const a = Math.max(left, u.valToPos(x0, "x", true)), b = Math.min(right, u.valToPos(x1, "x", true));
        if (b > a) ctx.fillRect(a, top, Math.max(b - a, 1), height);
      }
      ctx.restore();
    };
  }

  // Wheel: zoom about the cursor; shift-drag: pan. Neither leaves the data's range.
  function wheelAndPan(chart) {
    const u = chart.plot, over = u.over;
    const clamp = (min, max) => {
      const full = xRange(chart), span = Math.min(max - min, full.max - full.min);
      if (min < full.min) (min = full.min), (max = min + span);
      if (max > full.max) (max = full.max), (min = max - span);
      return { min, max };
    };
    over.addEventListener(
      "wheel",
      (e) => {
        e.preventDefault();
        const { min, max } = u.scales.x, at = u.posToVal(e.offsetX, "x");
        const f = e.deltaY < 0 ? 0.8 : 1.25;
        u.setScale("x", clamp(at - (at - min) * f, at + (max - at) * f));
      },
      { passive: false }
    );
    u.root.addEventListener(
      "mousedown",
      (e) => {
        if (!e.shiftKey || e.button !== 0) return;
        e.stopPropagation();  // not a zoom selection
        e.preventDefault();
        const start = e.clientX, { min, max } = u.scales.x, perPx = (max - min) / u.over.clientWidth;
        const move = (m) => {
          const dx = (m.clientX - start) * perPx;
          u.setScale("x", clamp(min - dx, max - dx));
        };
        const up = () => {
          window.removeEventListener("mousemove", move);
          window.removeEventListener("mouseup", up);
        };
        window.addEventListener("mousemove", move);
        window.addEventListener("mouseup", up);
      },
      true
    );
  }

  function seriesOptions(spec) {
    const out = [{ label: withUnit(spec.x.label, spec.x.unit), value: (u, v) => valueText(v, spec.x.unit) }];
    spec.series.forEach((s, k) => {
      const colour = colours[k % colours.length];
      const o = {
        label: withUnit(s.label, s.unit),
        scale: s.axis === 1 ? "y2" : "y",
        stroke: colour,
        width: 1.5,
        value: (u, v) => valueText(v, s.unit),
        points: { show: false },
      };
      // A reference (a target, a measurement) is drawn wide, light and dashed, so the line
      // that follows it stays visible on top where the two coincide.
      if (s.role === "reference") Object.assign(o, { width: 4, stroke: colour + "80", dash: [8, 4] });
      else if (s.axis === 1) o.dash = [6, 3];
      if (spec.scatter) Object.assign(o, { paths: () => null, points: { show: true, size: 3, fill: colour } });
      out.push(o);
    });
    return out;
  }

  function lineChart(chart) {
    const { figure, spec, data } = chart;
    const twoAxes = spec.axes.length > 1;
    const holder = figure.querySelector(".plot-area");
    const axisLabel = (a) => withUnit(a.label, a.unit);
    const opts = {
      width: holder.clientWidth || 900,
      height: spec.height || 300,
      scales: { x: { time: false }, y: { auto: true }, y2: { auto: true } },
      axes: [
        { label: axisLabel(spec.x), labelSize: 24 },
        { scale: "y", label: axisLabel(spec.axes[0]), labelSize: 24, size: 60 },
      ].concat(twoAxes ? [{ scale: "y2", side: 1, label: axisLabel(spec.axes[1]), labelSize: 24, size: 60, grid: { show: false } }] : []),
      series: seriesOptions(spec),
      cursor: {
        drag: { x: true, y: false },
        // Only the cursor's position travels: zoom follows through setScale below.
        sync: chart.group ? { key: chart.group, scales: ["x", null], filters: { pub: (type) => type === "mousemove" || type === "mouseleave" || type === "mouseenter" } } : undefined,
      },
      legend: { live: true },
      hooks: {
        drawClear: [drawBands(spec.bands || [])],
        setScale: [(u, key) => key === "x" && chart.plot && follow(chart)],
      },
    };
    chart.plot = new uPlot(opts, data, holder);
    const range = chart.group && groups.get(chart.group).range;
    if (range) {
      following = true;  // joining the group's range, not moving it
      chart.plot.setScale("x", range);
      following = false;
    }
    wheelAndPan(chart);
    buttons(chart);
  }

  function linesCsv(chart) {
    const spec = chart.spec;
    return csvText([withUnit(spec.x.label, spec.x.unit)].concat(spec.series.map((s) => withUnit(s.label, s.unit))), chart.data);
  }

  // The chart's canvas under its title and above a legend of the series shown.
  function linesPng(chart) {
    const u = chart.plot, src = u.ctx.canvas, r = src.width / u.width;
    const shown = chart.spec.series.filter((s, k) => u.series[k + 1].show);
    const titleH = 30 * r, legendH = (10 + 18 * shown.length) * r;
    const canvas = document.createElement("canvas");
    canvas.width = src.width;
    canvas.height = src.height + titleH + legendH;
    const ctx = canvas.getContext("2d");
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.fillStyle = "#222222";
    ctx.font = "bold " + 15 * r + "px Helvetica, Arial, sans-serif";
    ctx.fillText(chart.spec.title, 10 * r, 20 * r);
    ctx.drawImage(src, 0, titleH);
    ctx.font = 12 * r + "px Helvetica, Arial, sans-serif";
    shown.forEach((s, k) => {
      const y = src.height + titleH + (14 + 18 * k) * r, i = chart.spec.series.indexOf(s);
      ctx.fillStyle = colours[i % colours.length];
      ctx.fillRect(10 * r, y - 5 * r, 22 * r, 3 * r);
      ctx.fillStyle = "#222222";
      ctx.fillText(withUnit(s.label, s.unit), 40 * r, y);
    });
    return canvas.toDataURL("image/png");
  }

  // ---- SVG figures ----

  function svgChart(figure) {
    const svg = figure.querySelector("svg.plot"), frame = svg.querySelector("rect.frame");
    const readout = figure.querySelector(".readout");
    const chart = { figure, svg, kind: svg.dataset.kind || "svg", spec: { title: figure.dataset.title || "" } };
    if (frame && readout) {
      const f = (k) => Number(frame.getAttribute(k));
      const xLabel = svg.querySelector(".x-label"), yLabel = svg.querySelector(".y-label");
      svg.addEventListener("mousemove", (e) => {
        const p = svg.createSVGPoint();
        p.x = e.clientX;
        p.y = e.clientY;
        const at = p.matrixTransform(svg.getScreenCTM().inverse());
        const fx = (at.x - f("x")) / f("width"), fy = 1 - (at.y - f("y")) / f("height");
        if (fx < 0 || fx > 1 || fy < 0 || fy > 1) return;
        const x = f("data-x-lo") + fx * (f("data-x-hi") - f("data-x-lo"));
        const y = f("data-y-lo") + fy * (f("data-y-hi") - f("data-y-lo"));
        const cell = e.target.closest("[data-readout]");
        let text = (xLabel ? xLabel.textContent : "x") + " " + number(x);
        if (chart.kind !== "bars") text += ", " + (yLabel ? yLabel.textContent : "y") + " " + number(y);
        readout.textContent = text + (cell ? ": " + cell.dataset.readout : "");
      });
    }
    return chart;
  }

  // Every element with data-csv-row: its comma-separated values under the figure's data-csv-header.
  function svgCsv(chart) {
    const header = (chart.svg.dataset.csvHeader || "").split("|");
    const rows = [header.map(csvField).join(",")];
    for (const e of chart.svg.querySelectorAll("[data-csv-row]")) rows.push(e.dataset.csvRow);
    return rows.join("\n") + "\n";
  }

  function svgPng(chart) {
    return new Promise((resolve, reject) => {
      const svg = chart.svg, w = svg.width.baseVal.value, h = svg.height.baseVal.value;
      const copy = svg.cloneNode(true);
      copy.setAttribute("xmlns", "http://www.w3.org/2000/svg");
      const img = new Image();
      img.onload = () => {
        const canvas = document.createElement("canvas");
        canvas.width = 2 * w;
        canvas.height = 2 * h;
        const ctx = canvas.getContext("2d");
        ctx.fillStyle = "#ffffff";
        ctx.fillRect(0, 0, canvas.width, canvas.height);
        ctx.drawImage(img, 0, 0, canvas.width, canvas.height);
        resolve(canvas.toDataURL("image/png"));
      };
      img.onerror = () => reject(new Error("the SVG did not load as an image"));
      img.src = "data:image/svg+xml;charset=utf-8," + encodeURIComponent(new XMLSerializer().serializeToString(copy));
    });
  }

  // ---- the page ----

  function buttons(chart) {
    const bar = chart.figure.querySelector(".tools");
    if (!bar || isStatic()) return;
    const add = (label, title, action) => {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = label;
      b.title = title;
      b.addEventListener("click", action);
      bar.appendChild(b);
    };
    const name = chart.spec.title;
    if (chart.kind === "lines") add("Reset zoom", "the whole time range, on every linked chart", () => resetGroup(chart));
    add("PNG", "save this chart as a picture", async () => download(fileName(name, ".png"), await chart.png()));
    add("CSV", "save the data of this chart", () => download(fileName(name, ".csv"), csvUrl(chart.csv())));
  }

  // The x columns, each shared by the charts after it up to the next (plot_page.cpp), parsed once.
  const xColumns = [];
  const xColumn = (k) => xColumns[k] || (xColumns[k] = JSON.parse(document.querySelectorAll("script.chart-x")[k].textContent));

  // A time-series chart is parsed and drawn by ensure(), once.
  function pendingLineChart(figure) {
    const spec = JSON.parse(figure.querySelector("script.chart-spec").textContent);
    const chart = { figure, spec, data: null, plot: null, group: spec.group || "", kind: "lines" };
    chart.ensure = () => {
      if (chart.plot) return chart;
      chart.data = [xColumn(Number(figure.dataset.x))].concat(JSON.parse(figure.querySelector("script.chart-data").textContent));
      lineChart(chart);
      return chart;
    };
    chart.csv = () => linesCsv(chart.ensure());
    chart.png = () => Promise.resolve(linesPng(chart.ensure()));
    if (chart.group) {
      if (!groups.has(chart.group)) groups.set(chart.group, { members: [], range: null });
      groups.get(chart.group).members.push(chart);
    }
    return chart;
  }

  const near = (figure) => {
    const r = figure.getBoundingClientRect();
    return isStatic() || (r.bottom > -400 && r.top < window.innerHeight + 400);
  };
  const later = "IntersectionObserver" in window
    ? new IntersectionObserver((entries) => {
        for (const e of entries)
          if (e.isIntersecting) {
            later.unobserve(e.target);
            e.target.leverChart.ensure();
          }
      }, { rootMargin: "400px 0px" })
    : null;
  // Each figure as the parser reaches it (the page calls leverPage.add() right after it), so the
  // first charts are drawn while the rest of a long page still loads.
  function add(figure) {
    let chart;
    if (figure.classList.contains("lines")) {
      chart = pendingLineChart(figure);
      figure.leverChart = chart;
      if (near(figure) || !later) chart.ensure();
      else later.observe(figure);
    } else {
      chart = svgChart(figure);
      chart.ensure = () => chart;
      chart.csv = () => svgCsv(chart);
      chart.png = () => svgPng(chart);
      buttons(chart);
    }
    charts.push(chart);
    if (charts.length === 1) window.leverFirstChartAt = performance.now();  // bench/plot_paint.mjs
  }

  function done() {
    window.addEventListener("resize", () => {
      for (const c of charts)
        if (c.plot) c.plot.setSize({ width: c.figure.querySelector(".plot-area").clientWidth, height: c.plot.height });
    });
    window.leverChartsReady = true;
    window.leverChartsReadyAt = performance.now();  // bench/plot_paint.mjs: the charts in view drawn
  }

  window.leverEnsureAll = () => charts.forEach((c) => c.ensure());
  window.leverPage = { add: () => add(document.currentScript.previousElementSibling), done };
})();
