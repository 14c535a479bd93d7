// SPDX-License-Identifier: Apache-2.0
// The dashboard benchmark's browser clients: PAGES pages of URL, each in a headless Chromium, open
// for SECONDS; prints their latencies (dashboard.js's latency_ms: publication of a frame's first
// and last sensor frame to the page drawing it) as JSON.
//   node dashboard_pages.mjs URL PAGES SECONDS [CHROMIUM]
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const puppeteer = require(process.env.HK_NODE_MODULES + "/puppeteer-core");
const [url, pages, seconds, chromium = "/usr/bin/chromium"] = process.argv.slice(2);
// One browser each: a page in a background tab of a shared browser gets no animation frames,
// so it would never draw.
const launch = () => puppeteer.launch({ executablePath: chromium, headless: true, timeout: 60000,
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"] });
const browsers = [];
try {
  const tabs = [];
  for (let i = 0; i < Number(pages); i++) {
    const browser = await launch();
    browsers.push(browser);
    const page = await browser.newPage();
    await page.setViewport({ width: 1400, height: 1000 });
    await page.goto(url, { waitUntil: "load", timeout: 30000 });
    tabs.push(page);
  }
  await new Promise((done) => setTimeout(done, Number(seconds) * 1000));
  const out = [];
  for (const page of tabs) {
    out.push(await page.evaluate(() => ({ latency_ms: window.hkDashboard.latency_ms,
      dropped: window.hkDashboard.droppedForUs, busy_ms: window.hkDashboard.busy_ms,
      robots: Object.keys(window.hkDashboard.robots).length })));
  }
  console.log(JSON.stringify(out));
} finally {
  for (const b of browsers) await b.close();
}
