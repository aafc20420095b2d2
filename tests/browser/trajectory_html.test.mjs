// trajectory.html in a real browser: Debian's Chromium, headless, WebGL drawn on the CPU by
// SwiftShader, driven by playwright-core. For each case the test solves a problem with the
// release binary, opens the page from file:// with every non-file request refused, and checks
// that it starts without a script error or a request, draws as many capsules, obstacles,
// waypoints (and link meshes) as the problem has, shows the robot at a time where
// trajectory.csv has it, and paints a picture that is not blank.
//
//   cd tests/browser && npm ci && npm test        (after cargo build --release)
//
// Environment: TRAJOPT (the binary; default target/release/trajopt), CHROMIUM (default
// /usr/bin/chromium), LOADS (page loads timed per case, default 1), UPDATE_README_SCREENSHOT=1
// (rewrite docs/images/trajectory_html.png from the reference problem).

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, statSync, writeFileSync, mkdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';
import { parse as parseToml } from 'smol-toml';

const REPO = fileURLToPath(new URL('../..', import.meta.url));
const TRAJOPT = process.env.TRAJOPT || join(REPO, 'target/release/trajopt');
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const LOADS = Math.max(1, Number(process.env.LOADS || 1));

// Software WebGL (there is no GPU), and none of Chromium's own background connections, which
// this machine's closed network refuses.
const CHROMIUM_ARGS = [
  '--headless=new',
  '--no-sandbox',
  '--enable-unsafe-swiftshader',
  '--use-angle=swiftshader',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--disable-quic',
  '--no-first-run',
  '--disable-default-apps',
];

const CASES = [
  // The reference problem, and the same on a denser grid.
  { name: 'reference', problem: 'problems/fr3v2_pick_place.toml', set: [], meshes: 0 },
  { name: 'nodes_per_segment=16', problem: 'problems/fr3v2_pick_place.toml', set: ['grid.nodes_per_segment=16'], meshes: 0 },
  // Every obstacle shape, and the mesh test arm: its chain links carry three mesh files
  // (cube.stl, link.obj, wedge_binary.stl; see tests/models/capsules/mesh_arm.xml).
  { name: 'every shape with meshes', problem: 'tests/problems/html_every_shape.toml', set: [], meshes: 3 },
];

let browser;
let work;

before(async () => {
  work = mkdtempSync(join(tmpdir(), 'trajopt-html-'));
  browser = await chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_ARGS });
});

after(async () => {
  if (browser) await browser.close();
  if (work) rmSync(work, { recursive: true, force: true });
});

/** Solves `problem` into `out`; trajopt's exit code (0 verified, 1 not: the page is written either way). */
function solve(problem, out, set) {
  const args = ['solve', join(REPO, problem), '-o', out, '--quiet'];
  for (const s of set) args.push('--set', s);
  const run = spawnSync(TRAJOPT, args, { encoding: 'utf8' });
  assert.ok(run.status === 0 || run.status === 1, `trajopt ${args.join(' ')}: exit ${run.status}\n${run.stderr}`);
  return run.status;
}

/** trajectory.csv: sample times and end-effector positions. */
function readCsv(path) {
  const [header, ...lines] = readFileSync(path, 'utf8').trim().split('\n');
  const columns = header.split(',');
  const col = (name) => columns.indexOf(name);
  const rows = lines.map((l) => l.split(',').map(Number));
  return {
    time: rows.map((r) => r[col('time')]),
    ee: rows.map((r) => [r[col('ee_x')], r[col('ee_y')], r[col('ee_z')]]),
  };
}

/** The CSV's end-effector linearly interpolated at time t (its rows are the page's samples). */
function eeAt(csv, t) {
  const n = csv.time.length;
  let k = 0;
  while (k + 2 < n && csv.time[k + 1] <= t) k++;
  const a = (t - csv.time[k]) / (csv.time[k + 1] - csv.time[k]);
  return csv.ee[k].map((x, i) => (a === 0 ? x : x + (csv.ee[k + 1][i] - x) * a));
}

const distance = (p, q) => Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);

/** Opens a page from file:// with every other request refused and counted. */
async function open(file, hash) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
  const seen = { errors: [], requests: [] };
  page.on('pageerror', (e) => seen.errors.push(e.message));
  page.on('console', (m) => m.type() === 'error' && seen.errors.push(m.text()));
  const url = pathToFileURL(file).href;
  await page.route('**/*', (route) => {
    const requested = route.request().url();
    if (requested === url) return route.continue();
    seen.requests.push(requested);
    return route.abort();
  });
  await page.goto(url + (hash || ''));
  await page.waitForSelector('html[data-ready]', { timeout: 120000 });
  const ready = await page.getAttribute('html', 'data-ready');
  const message = await page.textContent('#message');
  assert.equal(ready, 'true', `the page did not start: ${message}`);
  return { page, seen };
}

/** Distinct colours of a PNG and the share of its commonest one, decoded by the browser. */
async function colours(png) {
  const page = await browser.newPage();
  try {
    return await page.evaluate(async (b64) => {
      const image = new Image();
      image.src = 'data:image/png;base64,' + b64;
      await image.decode();
      const canvas = new OffscreenCanvas(image.width, image.height);
      const g = canvas.getContext('2d');
      g.drawImage(image, 0, 0);
      const pixels = g.getImageData(0, 0, image.width, image.height).data;
      const counts = new Map();
      for (let i = 0; i < pixels.length; i += 4) {
        const key = (pixels[i] << 16) | (pixels[i + 1] << 8) | pixels[i + 2];
        counts.set(key, (counts.get(key) || 0) + 1);
      }
      return { distinct: counts.size, commonest: Math.max(...counts.values()) / (pixels.length / 4) };
    }, png.toString('base64'));
  } finally {
    await page.close();
  }
}

/** Pixels that differ between two same-size PNGs, as a share. */
async function changed(a, b) {
  const page = await browser.newPage();
  try {
    return await page.evaluate(async ([a64, b64]) => {
      const read = async (b64) => {
        const image = new Image();
        image.src = 'data:image/png;base64,' + b64;
        await image.decode();
        const canvas = new OffscreenCanvas(image.width, image.height);
        const g = canvas.getContext('2d');
        g.drawImage(image, 0, 0);
        return g.getImageData(0, 0, image.width, image.height).data;
      };
      const [p, q] = [await read(a64), await read(b64)];
      let differ = 0;
      for (let i = 0; i < p.length; i += 4) if (p[i] !== q[i] || p[i + 1] !== q[i + 1] || p[i + 2] !== q[i + 2]) differ++;
      return differ / (p.length / 4);
    }, [a.toString('base64'), b.toString('base64')]);
  } finally {
    await page.close();
  }
}

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

for (const c of CASES) {
  test(`trajectory.html: ${c.name}`, async (t) => {
    const out = join(work, c.name.replace(/[^a-z0-9]+/gi, '_'));
    const status = solve(c.problem, out, c.set);
    const file = join(out, 'trajectory.html');
    const spec = parseToml(readFileSync(join(REPO, c.problem), 'utf8'));
    const summary = JSON.parse(readFileSync(join(out, 'summary.json'), 'utf8'));
    const csv = readCsv(join(out, 'trajectory.csv'));
    const tf = summary.final_time;

    const loads = [];
    let opened = null;
    for (let k = 0; k < LOADS; k++) {
      if (opened) await opened.page.close();
      opened = await open(file);
      loads.push(await opened.page.evaluate(() => window.trajoptViewer.stats.firstFrameMs));
    }
    const { page, seen } = opened;
    const stats = await page.evaluate(() => window.trajoptViewer.stats);
    t.diagnostic(
      `${c.name}: exit ${status}, ${statSync(file).size} bytes, ${csv.time.length} samples, ` +
        `first frame ${loads.map((x) => x.toFixed(0)).join(', ')} ms (median ${median(loads).toFixed(0)}), ` +
        `renderer ${stats.renderer}, antialias ${stats.antialias}`,
    );

    // No script error and nothing fetched.
    assert.deepEqual(seen.errors, []);
    assert.deepEqual(stats.errors, []);
    assert.deepEqual(seen.requests, []);

    // The scene drew what the problem has.
    const drawn = stats.drawn;
    assert.equal(drawn.capsules, spec.capsules.length, 'capsules drawn');
    assert.equal(drawn.obstacles, spec.obstacles.length, 'obstacles drawn');
    assert.equal(drawn.waypoints, spec.waypoints.length, 'waypoints drawn');
    assert.equal(drawn.meshes, c.meshes, 'link meshes drawn');
    assert.equal(stats.data.samples, csv.time.length);
    assert.equal(stats.finalTime, csv.time[csv.time.length - 1]);
    assert.ok(Math.abs(stats.finalTime - tf) < 1e-12, `final time ${stats.finalTime} vs summary ${tf}`);

    // At t_f / 2 the robot is where trajectory.csv has it: the end-effector the page drew, and
    // the drawn end of every capsule that ends at the end-effector.
    const capsulesToEe = spec.capsules.map((cap, k) => [cap, k]).filter(([cap]) => cap.to === 'ee');
    for (const time of [tf / 2, csv.time[Math.floor(csv.time.length / 3)]]) {
      const shown = await page.evaluate((time) => window.trajoptViewer.seek(time), time);
      assert.equal(shown.time, time);
      const expected = eeAt(csv, time);
      const error = distance(shown.ee, expected);
      t.diagnostic(`${c.name}: end-effector at t = ${time.toFixed(6)} s off trajectory.csv by ${error.toExponential(2)} m`);
      assert.ok(error <= 1e-6, `end-effector ${shown.ee} vs ${expected}`);
      for (const [cap, k] of capsulesToEe) {
        const end = shown.capsules[k][1];
        assert.ok(distance(end, expected) <= 1e-6, `capsule ${cap.name} ends at ${end}, not ${expected}`);
      }
    }

    // A picture, not a blank: many colours, none covering most of the scene; and the robot
    // moves between the start and t_f / 2.
    const stage = page.locator('#stage');
    const middle = await stage.screenshot();
    const picture = await colours(middle);
    t.diagnostic(`${c.name}: screenshot of the scene ${picture.distinct} colours, commonest ${(100 * picture.commonest).toFixed(1)} %`);
    assert.ok(picture.distinct >= 200, `only ${picture.distinct} colours`);
    assert.ok(picture.commonest < 0.8, `one colour covers ${(100 * picture.commonest).toFixed(1)} %`);
    await page.evaluate(() => window.trajoptViewer.seek(0));
    const start = await stage.screenshot();
    assert.ok((await changed(start, middle)) > 0.005, 'the scene at t = 0 and at t_f / 2 look the same');

    if (c.name === 'reference' && process.env.UPDATE_README_SCREENSHOT) {
      // The README's picture: the arm just past the ball.
      const shot = await open(file, `#t=${(0.72 * tf).toFixed(3)}`);
      const path = join(REPO, 'docs/images/trajectory_html.png');
      mkdirSync(dirname(path), { recursive: true });
      writeFileSync(path, await shot.page.screenshot({ fullPage: true }));
      await shot.page.close();
      t.diagnostic(`wrote ${path}`);
    }
    await page.close();
  });
}
