// Browser test of the `graspsim serve` page: playwright-core drives Debian's chromium (headless,
// software WebGL) through a whole session on a shipped scene, checking the page's state and a
// screenshot at each step. Run by ctest (label browser) as
//   node --test tests/planner/serve/page_test.mjs
// with GRASPSIM_BINARY (the graspsim program); GRASPSIM_SCENE picks the scene (default the
// cylinder), GRASPSIM_POINT the part-frame point to click (m, "x,y,z"), GRASPSIM_SCREENSHOTS
// where the screenshots go (default a temporary folder, printed).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const web = path.join(root, 'planner/serve/web');
const { chromium } = createRequire(path.join(web, 'package.json'))('playwright-core');
const binary = process.env.GRASPSIM_BINARY || path.join(root, 'build/planner/graspsim');
const scene = process.env.GRASPSIM_SCENE || path.join(root, 'scenes/cylinder.yaml');
const point = (process.env.GRASPSIM_POINT || '0.012,0.008,0.15').split(',').map(Number);
const grip = process.env.GRASPSIM_GRIP || 'Spherical Grip';
const budget = process.env.GRASPSIM_TIME_S || '3';
const shots = process.env.GRASPSIM_SCREENSHOTS || fs.mkdtempSync(path.join(os.tmpdir(), 'graspsim_page_'));
const out = fs.mkdtempSync(path.join(os.tmpdir(), 'graspsim_page_out_'));

// starts `graspsim serve` on a free port; resolves with the process and the page's address
function startServer() {
  const child = spawn(binary, ['serve', scene, '--port', '0', '--threads', '2', '-o', out],
                      { stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  return new Promise((resolve, reject) => {
    child.stdout.on('data', (d) => {
      log += d;
      const m = log.match(/open (http:\/\/\S+)/);
      if (m) resolve({ child, url: m[1], log: () => log });
    });
    child.stderr.on('data', (d) => { log += d; });
    child.on('exit', (code) => reject(new Error(`graspsim serve exited ${code}: ${log}`)));
  });
}

const screenshots = [];
async function shot(page, name) {
  const file = path.join(shots, `${String(screenshots.length + 1).padStart(2, '0')}_${name}.png`);
  const bytes = await page.locator('body').screenshot({ path: file });
  assert.ok(bytes.length > 20000, `${name}: screenshot of ${bytes.length} bytes looks empty`);
  for (const earlier of screenshots)
    assert.notDeepEqual(bytes, earlier.bytes, `${name}: the same picture as ${earlier.name}`);
  screenshots.push({ name, bytes });
  console.log(`screenshot ${file} (${bytes.length} bytes)`);
}

const stateOf = (page) => page.evaluate(() => JSON.parse(JSON.stringify(window.graspsim.state)));

test('a whole session in the browser: colour, click, grip, plan, open the best grasp, shake, save',
     { timeout: 300000 }, async (t) => {
  const server = await startServer();
  const browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--no-first-run', '--disable-quic'],
  });
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  try {
    await t.test('the page opens on the scene', async () => {
      await page.goto(server.url);
      await page.waitForFunction(() => window.graspsim && window.graspsim.state.ready, null, { timeout: 60000 });
      assert.equal(await page.locator('.grip').count(), 9);
      await page.waitForFunction(() => [...document.querySelectorAll('.grip img')].every((i) => i.complete && i.naturalWidth > 0),
                                 null, { timeout: 60000 });
      await shot(page, 'opened');
    });

    await t.test('the clearance colouring shows its legend and suggestions', async () => {
      await page.locator('input[name=colour][value=clearance]').check();
      await page.waitForFunction(() => !document.getElementById('legend').hidden &&
                                       document.querySelectorAll('#suggestions button').length > 0,
                                 null, { timeout: 120000 });
      assert.equal((await stateOf(page)).colour, 'clearance');
      assert.match(await page.locator('#legend-lo').textContent(), /mm$/);
      await shot(page, 'clearance');
    });

    await t.test('a click on a known surface point sets the approach there', async () => {
      const at = await page.evaluate((p) => window.graspsim.project(p), point);
      const seen = await page.evaluate(({ x, y }) => window.graspsim.hitsPart(x, y), at);
      assert.ok(seen, 'the point is not on the part as drawn');
      assert.ok(Math.hypot(...seen.map((v, i) => v - point[i])) < 0.003, `the pixel shows ${seen}, not ${point}`);
      await page.mouse.click(at.x, at.y);
      await page.waitForFunction(() => window.graspsim.state.approach && window.graspsim.state.approach.tilt_deg, null);
      await page.waitForFunction((p) => {
        const a = window.graspsim.state.approach;
        return Math.hypot(...a.snapped.map((v, i) => v - p[i])) < 0.003;
      }, point, { timeout: 10000 });
      const s = await stateOf(page);
      assert.ok(s.approach.arrow.every(Number.isFinite));
      await shot(page, 'clicked');
    });

    await t.test('a grip is picked from the thumbnails', async () => {
      await page.locator('.grip[data-name="Tip Pinch"]').click();
      await page.waitForFunction(() => window.graspsim.state.grip === 'Tip Pinch');
      await page.locator(`.grip[data-name="${grip}"]`).click();
      await page.waitForFunction((g) => window.graspsim.state.grip === g, grip);
      assert.equal(await page.locator('.grip.selected').count(), 1);
      assert.equal(await page.locator('.grip.selected').getAttribute('data-name'), grip);
    });

    await t.test('a short plan shows live progress and then the ranked grasps', async () => {
      await page.locator('#time-budget').fill(budget);
      await page.locator('#plan').click();
      await page.waitForFunction(() => window.graspsim.state.plan.state === 'running' &&
                                       window.graspsim.state.plan.samples > 0, null, { timeout: 30000 });
      await page.locator('#plan-status').scrollIntoViewIfNeeded();
      await shot(page, 'planning');
      await page.waitForFunction(() => window.graspsim.state.plan.state !== 'running' &&
                                       window.graspsim.state.grasps.length > 0, null, { timeout: 120000 });
      const s = await stateOf(page);
      assert.equal(s.plan.state, 'done');
      assert.ok(s.plan.usable > 0 && s.plan.force_closure >= s.plan.usable);
      assert.equal(await page.locator('#grasps tbody tr').count(), s.grasps.length);
      assert.match(await page.locator('#plan-status').textContent(), /done: \d+ samples, \d+ force closure/);
      console.log(`plan: ${s.plan.samples} samples, ${s.plan.usable} usable, best epsilon ${s.plan.best_epsilon}, ` +
                  `${s.grasps.length} distinct`);
    });

    await t.test('the best grasp opens with its hand, contacts and friction cones', async () => {
      const best = (await stateOf(page)).grasps[0];
      await page.locator('#grasps tbody tr').first().click();
      await page.waitForFunction((id) => window.graspsim.state.selected && window.graspsim.state.selected.id === id, best.id);
      const s = await stateOf(page);
      assert.ok(s.selected.contact_points.length >= 2);
      assert.match(await page.locator('#grasp-detail').textContent(), new RegExp(`grasp ${best.id} `));
      await shot(page, 'best_grasp');
    });

    await t.test('the shake runs and its motion replays', async () => {
      await page.locator('#shake').click();
      await page.waitForFunction(() => window.graspsim.state.shake, null, { timeout: 120000 });
      const s = await stateOf(page);
      assert.ok(s.shake.frames.length > 30);
      assert.equal(s.shake.outcome.verdict, (await page.locator('#shake-status span').textContent()));
      await page.waitForFunction(() => window.graspsim.state.replayFrame > 10, null, { timeout: 30000 });
      await page.locator('#shake-status').scrollIntoViewIfNeeded();
      await shot(page, 'shake_replay');
      console.log(`shake: ${s.shake.outcome.verdict}`);
    });

    await t.test('save writes the scene, grasps.json and a PNG', async () => {
      await page.locator('#save').click();
      await page.waitForFunction(() => window.graspsim.state.saved, null, { timeout: 60000 });
      for (const f of ['scene.yaml', 'grasps.json', 'grasp.png'])
        assert.ok(fs.statSync(path.join(out, f)).size > 0, f);
      assert.match(await page.locator('#saved').textContent(), /scene\.yaml/);
    });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }

  // Ctrl-C: stops cleanly and leaves the saved files as they were
  const before = fs.readFileSync(path.join(out, 'grasps.json'));
  const code = await new Promise((resolve) => {
    server.child.removeAllListeners('exit');
    server.child.on('exit', (c) => resolve(c));
    server.child.kill('SIGINT');
  });
  assert.equal(code, 0, server.log());
  assert.match(server.log(), /graspsim serve: stopped/);
  assert.deepEqual(fs.readFileSync(path.join(out, 'grasps.json')), before);
  fs.rmSync(out, { recursive: true, force: true });
});
