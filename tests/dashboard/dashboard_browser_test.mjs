// SPDX-License-Identifier: Apache-2.0
// The dashboard in a real browser (Debian's headless Chromium, driven by puppeteer-core) while a
// run goes on: every panel has data, the values shown change, no error reaches the console.
// Writes what the page showed as JSON (the caller compares det A with the monitor's record) and
// a screenshot. RESULT.json.ready appears once the page is loaded (before any robot runs).
//   node dashboard_browser_test.mjs URL SCREENSHOT.png RESULT.json [CHROMIUM]
import { createRequire } from "node:module";
import { writeFileSync } from "node:fs";

const require = createRequire(import.meta.url);
const puppeteer = require(process.env.HK_NODE_MODULES + "/puppeteer-core");
const [url, screenshot, resultPath, chromium = "/usr/bin/chromium"] = process.argv.slice(2);

const result = { console_errors: [], page_errors: [], checks: {} };
const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
  timeout: 60000,
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1000 });
  page.on("console", (m) => { if (m.type() === "error") result.console_errors.push(m.text()); });
  page.on("pageerror", (e) => result.page_errors.push(String(e)));
  page.on("requestfailed", (r) => result.console_errors.push("request failed: " + r.url()));
  await page.goto(url, { waitUntil: "load", timeout: 30000 });
  writeFileSync(resultPath + ".ready", "loaded\n");  // the caller starts the run now
  // A robot's section with a det A shown, and every chart with more than 10 points (what the
  // first check asks of it: on a slow machine the spectra and the matrices come last).
  await page.waitForFunction(() => {
    const r = Object.values(window.hkDashboard.robots)[0];
    if (!(r && r.step !== null && r.sensors.t.length > 10 && r.motors.t.length > 10 &&
          r.path.x.length > 10 && r.matrices && r.health && r.health.plant && r.health.controller)) {
      return false;
    }
    const points = Object.values(r.charts).flatMap((c) => c.data.slice(c.mode === 2 ? 1 : 0)
      .map((d) => (c.mode === 2 ? d[0].length : d.length)));
    return points.length > 0 && Math.min(...points) > 10 &&
      r.node.querySelectorAll('[data-matrix="A"] td').length > 0 &&
      r.node.querySelectorAll("table.health tr[data-daemon]").length >= 2;
  }, { timeout: 60000, polling: 200 });
  const read = () => page.evaluate(() => {
    const r = Object.values(window.hkDashboard.robots)[0];
    const q = (sel) => r.node.querySelector(sel);
    const chartPoints = (c) => c.data.slice(c.mode === 2 ? 1 : 0)
      .map((d) => (c.mode === 2 ? d[0].length : d.length));
    return {
      robot: r.node.dataset.robot,
      step_shown: q('[data-field="step"]').textContent,
      det_A_shown: q('[data-field="det_A"]').textContent,
      det_A_step: q('[data-field="det_A"]').dataset.step,
      learning: q('[data-field="learning"]').dataset.state,
      points: Object.fromEntries(Object.entries(r.charts).map(([k, c]) => [k, chartPoints(c)])),
      canvases: [...r.node.querySelectorAll("canvas")].length,
      matrix_cells: { A: q('[data-matrix="A"]').querySelectorAll("td").length,
                      C: q('[data-matrix="C"]').querySelectorAll("td").length },
      A_first_cell: q('[data-matrix="A"] td').textContent,
      health_rows: [...q("table.health").querySelectorAll("tr[data-daemon]")].map((tr) => tr.dataset.daemon),
      frames: window.hkDashboard.frames,
      control: window.hkDashboard.control,
      in_force: Object.fromEntries([...q("table.in-force").querySelectorAll("tr[data-param]")]
        .map((tr) => [tr.dataset.param, Number(tr.cells[1].textContent)])),
      marks: r.marks.map((m) => m.label),
      form_status: q(".form-status").textContent,
      answers_shown: [...q("ol.answers").querySelectorAll("li")].map((li) => li.textContent),
      n: r.n, m: r.m,
      contours: q('[data-panel="path"]').dataset.contours || "0",
      terrain: window.hkDashboard.terrain,
      errors: window.hkDashboard.errors,
    };
  });
  const first = await read();
  if (first.control) {  // a parameter set from the page, as a user would: the form
    await page.waitForFunction(() => Object.keys(Object.values(window.hkDashboard.robots)[0].inForce).length > 0,
                               { timeout: 20000, polling: 100 });
    result.before_set = await read();
    const form = `section[data-robot="${first.robot}"] .param-form`;
    await page.select(`${form} select[name="name"]`, "eps_c");
    await page.type(`${form} input[name="value"]`, "0.05");
    await page.click(`${form} button[type="submit"]`);
    await page.waitForFunction(() => {
      const r = Object.values(window.hkDashboard.robots)[0];
      return r.marks.length > 0 && r.inForce.eps_c === 0.05;
    }, { timeout: 20000, polling: 100 });
    // A learning switch from the page: the model's learning off, and the header says so.
    await page.select(`${form} select[name="name"]`, "learn_model");
    await page.$eval(`${form} input[name="value"]`, (el) => { el.value = ""; });
    await page.type(`${form} input[name="value"]`, "0");
    await page.click(`${form} button[type="submit"]`);
    await page.waitForFunction(() => {
      const r = Object.values(window.hkDashboard.robots)[0];
      return r.inForce.learn_model === 0 &&
        r.node.querySelector('[data-field="learning"]').textContent.includes("A off");
    }, { timeout: 20000, polling: 100 });
    result.learning_switch = await page.evaluate(() => Object.values(window.hkDashboard.robots)[0]
      .node.querySelector('[data-field="learning"]').textContent);
    // A command the monitor refuses (a robot it does not track): the page is told why.
    await page.evaluate(() => window.hkDashboard.socket.send(
      JSON.stringify({ type: "set", robot: "nobody", name: "eps_c", value: 1 })));
    await page.waitForFunction(() => window.hkDashboard.refused.length > 0, { timeout: 10000, polling: 100 });
    result.refused = await page.evaluate(() => ({ list: window.hkDashboard.refused,
                                                  shown: document.getElementById("refused").textContent }));
  }
  await new Promise((done) => setTimeout(done, 3000));
  await page.waitForFunction((step) => {
    const r = Object.values(window.hkDashboard.robots)[0];
    return r.step !== null && String(r.step) !== step;
  }, { timeout: 30000, polling: 200 }, first.det_A_step);
  const second = await read();
  result.first = first;
  result.second = second;
  await page.screenshot({ path: screenshot, fullPage: true });
} finally {
  await browser.close();
}
writeFileSync(resultPath, JSON.stringify(result, null, 2) + "\n");
