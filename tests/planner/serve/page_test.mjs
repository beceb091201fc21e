// Browser test of the `graspsim serve` page: playwright-core drives Debian's chromium (headless,
// software WebGL) through a whole session on a shipped scene, checking the page's state and a
// screenshot at each step. Run by ctest (label browser) as
//   node --test tests/planner/serve/page_test.mjs
// with GRASPSIM_BINARY (the graspsim program); GRASPSIM_SCENE picks the scene (default the
// cylinder), GRASPSIM_POINT the part-frame point to click (m, "x,y,z"), GRASPSIM_SCREENSHOTS
// where the screenshots go (default a temporary folder, printed). A second session plans pairs
// on a two-hand scene (GRASPSIM_TWO_HAND_SCENE, default the beam; GRASPSIM_SECOND_POINT the
// second hand's point; GRASPSIM_PAIR_SAMPLES samples per hand, default 8).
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
const twoHandScene = process.env.GRASPSIM_TWO_HAND_SCENE || path.join(root, 'scenes/beam_two_hands.yaml');
const secondPoint = (process.env.GRASPSIM_SECOND_POINT || '-0.25,0.005,0.02').split(',').map(Number);
const pairSamples = process.env.GRASPSIM_PAIR_SAMPLES || '8';

// starts `graspsim serve` on a free port; resolves with the process and the page's address
function startServer(sceneFile = scene, outDir = out) {
  const child = spawn(binary, ['serve', sceneFile, '--port', '0', '--threads', '2', '-o', outDir],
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

const launch = () => chromium.launch({
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
         '--disable-background-networking', '--disable-component-update', '--disable-sync',
         '--no-first-run', '--disable-quic'],
});

// clicks a part-frame point of the part as drawn (checking the pixel shows that point)
async function clickPoint(page, p) {
  const at = await page.evaluate((q) => window.graspsim.project(q), p);
  const seen = await page.evaluate(({ x, y }) => window.graspsim.hitsPart(x, y), at);
  assert.ok(seen, 'the point is not on the part as drawn');
  assert.ok(Math.hypot(...seen.map((v, i) => v - p[i])) < 0.003, `the pixel shows ${seen}, not ${p}`);
  await page.mouse.click(at.x, at.y);
}

// a page of the browser at the server's address, once it has loaded the scene; page errors are
// collected in `errors`. When it fails, the browser and the server are stopped (the server would
// keep node running).
async function openPage(browser, server) {
  try {
    return await loadPage(browser, server.url);
  } catch (e) {
    await browser.close();
    server.child.removeAllListeners('exit');
    server.child.kill('SIGKILL');
    throw e;
  }
}

async function loadPage(browser, url) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  // (not waiting for "load": that waits for the grip thumbnails, which the server renders on
  // demand; the first subtest waits for them)
  await page.goto(url, { waitUntil: 'domcontentloaded', timeout: 60000 });
  await page.waitForFunction(() => window.graspsim && window.graspsim.state.ready, null, { timeout: 60000 });
  return { page, errors };
}

const near = (a, b, tol) => Math.hypot(...a.map((v, i) => v - b[i])) < tol;

test('a whole session in the browser: colour, click, grip, plan, open the best grasp, shake, save',
     { timeout: 300000 }, async (t) => {
  const server = await startServer();
  const browser = await launch();
  const { page, errors } = await openPage(browser, server);
  try {
    await t.test('the page opens on the scene', async () => {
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
      await clickPoint(page, point);
      await page.waitForFunction(() => window.graspsim.state.approach && window.graspsim.state.approach.tilt_deg, null);
      await page.waitForFunction((p) => {
        const a = window.graspsim.state.approach;
        return Math.hypot(...a.snapped.map((v, i) => v - p[i])) < 0.003;
      }, point, { timeout: 10000 });
      const s = await stateOf(page);
      assert.ok(s.approach.arrow.every(Number.isFinite));
      await shot(page, 'clicked');
    });

    await t.test("the page's tilt inverts the planner's: solveTilt then tiltDirection gives the direction back", async () => {
      const worst = await page.evaluate(() => {
        const { solveTilt, tiltDirection } = window.graspsim;
        let err = 0, solved = 0, seed = 7;
        const rand = () => { seed = (seed * 16807) % 2147483647; return seed / 2147483647 * 2 - 1; };
        for (let k = 0; k < 200; ++k) {
          const u = [rand(), rand(), rand()];
          const n = Math.hypot(...u);
          const unit = u.map((x) => x / n);
          const tilt = [rand() * 70, rand() * 70];
          const v = tiltDirection(unit, tilt);
          const back = solveTilt(unit, v);
          if (!back) continue;
          ++solved;
          err = Math.max(err, Math.hypot(...tiltDirection(unit, back).map((x, i) => x - v[i])));
        }
        return { err, solved };
      });
      assert.ok(worst.solved >= 190, `only ${worst.solved} of 200 tilts solved`);
      assert.ok(worst.err < 1e-9, `direction off by ${worst.err}`);
    });

    await t.test("dragging the arrow's handle tilts the approach; the sliders follow and the session has it", async () => {
      const before = (await stateOf(page)).approach;
      const h = await page.evaluate(() => window.graspsim.handle('first'));
      const view = await page.locator('#view canvas').boundingBox();
      assert.ok(h.x > view.x + 50 && h.x < view.x + view.width - 50 && h.y > view.y + 10 &&
                h.y < view.y + view.height - 30, `the handle at ${h.x}, ${h.y} is out of view`);
      await page.mouse.move(h.x, h.y);
      await page.mouse.down();
      for (let k = 1; k <= 6; ++k) await page.mouse.move(h.x + 7 * k, h.y + 3 * k);
      await page.mouse.up();
      await page.waitForFunction(() => {
        const a = window.graspsim.state.approach;
        return Math.hypot(...a.tilt_deg) >= 3;
      }, null, { timeout: 10000 });
      const a = (await stateOf(page)).approach;
      assert.ok(near(a.snapped, before.snapped, 1e-9), 'the drag moved the point');
      // (the sliders step by whole degrees; the server's degrees come back through radians)
      assert.equal(Number(await page.locator('#tilt-a').inputValue()), Math.round(a.tilt_deg[0]));
      assert.equal(Number(await page.locator('#tilt-b').inputValue()), Math.round(a.tilt_deg[1]));
      assert.ok(Math.abs(a.tilt_deg[0] - Math.round(a.tilt_deg[0])) < 1e-9 &&
                Math.abs(a.tilt_deg[1] - Math.round(a.tilt_deg[1])) < 1e-9, `tilt ${a.tilt_deg}`);
      // the server's arrow is the page's tilt of the inward normal
      const expected = await page.evaluate((q) => window.graspsim.tiltDirection(q.normal.map((x) => -x), q.tilt_deg), a);
      assert.ok(near(a.arrow, expected, 1e-9), `arrow ${a.arrow}, expected ${expected}`);
      // the session plans with it
      const scene = await page.evaluate(() => fetch('/api/scene').then((r) => r.json()));
      assert.deepEqual(scene.approach.tilt_deg, a.tilt_deg);
      console.log(`dragged: tilt ${a.tilt_deg} deg`);
      await shot(page, 'tilted');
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

    await t.test("the skin toggle draws the hand's skin", async () => {
      const links = (await stateOf(page)).handTriangles;
      const started = Date.now();
      await page.locator('#skin').check();
      await page.waitForFunction(() => window.graspsim.state.look === 'skin', null, { timeout: 60000 });
      const s = await stateOf(page);
      assert.ok(s.handTriangles > links, `skin ${s.handTriangles} triangles, links ${links}`);
      console.log(`skin: ${s.handTriangles} triangles (links ${links}), shown after ${Date.now() - started} ms`);
      await shot(page, 'best_grasp_skin');
    });

    await t.test('the shake runs and its motion replays', async () => {
      await page.locator('#shake').click();
      await page.waitForFunction(() => window.graspsim.state.shake, null, { timeout: 120000 });
      const s = await stateOf(page);
      // (a grasp that loses the part at once has a short replay: the tilted approach of the drag
      // above may give one)
      assert.ok(s.shake.frames.length >= 2, `${s.shake.frames.length} frames`);
      assert.equal(s.shake.outcome.verdict, (await page.locator('#shake-status span').textContent()));
      await page.waitForFunction((n) => window.graspsim.state.replayFrame >= Math.min(10, n - 1),
                                 s.shake.frames.length, { timeout: 30000 });
      await page.locator('#shake-status').scrollIntoViewIfNeeded();
      await shot(page, 'shake_replay');
      console.log(`shake: ${s.shake.outcome.verdict}, ${s.shake.frames.length} frames`);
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

test("a two-hand session: the second hand's point and tilt, pairs planned, both hands shown",
     { timeout: 300000 }, async (t) => {
  const twoOut = fs.mkdtempSync(path.join(os.tmpdir(), 'graspsim_page_pair_'));
  const server = await startServer(twoHandScene, twoOut);
  const browser = await launch();
  const { page, errors } = await openPage(browser, server);
  try {
    await t.test('the page shows both hands\' arrows and asks for a sample count', async () => {
      const s = await stateOf(page);
      assert.ok(s.second && s.second.approach, 'no second hand');
      assert.equal(await page.locator('#pick-hand-row').isVisible(), true);
      assert.equal(await page.locator('#samples').isVisible(), true);
      assert.equal(await page.locator('#time-budget').isVisible(), false);
    });

    await t.test("a click sets the second hand's point and the sliders its tilt, the first hand's stay", async () => {
      const first = (await stateOf(page)).approach;
      await page.locator('input[name=pick-hand][value=second]').check();
      await clickPoint(page, secondPoint);
      await page.waitForFunction((p) => {
        const a = window.graspsim.state.second.approach;
        return Math.hypot(...a.snapped.map((v, i) => v - p[i])) < 0.003;
      }, secondPoint, { timeout: 10000 });
      await page.locator('#tilt-b').fill('10');
      await page.waitForFunction(() => Math.abs(window.graspsim.state.second.approach.tilt_deg[1] - 10) < 1e-9, null, { timeout: 10000 });
      const s = await stateOf(page);
      assert.deepEqual(s.approach, first, 'the first hand\'s approach changed');
      const scene = await page.evaluate(() => fetch('/api/scene').then((r) => r.json()));
      assert.ok(near(scene.second_hand.approach.tilt_deg, [0, 10], 1e-9), `${scene.second_hand.approach.tilt_deg}`);
      assert.ok(near(scene.second_hand.approach.snapped, s.second.approach.snapped, 1e-12));
      // both open hands where their approaches start
      await page.waitForFunction(() => window.graspsim.state.startHands === 2, null, { timeout: 30000 });
      await shot(page, 'pair_points');
    });

    await t.test('pairs plan with a small sample count and the best pair shows both hands', async () => {
      await page.locator('#samples').fill(pairSamples);
      await page.locator('#plan').click();
      await page.waitForFunction(() => window.graspsim.state.plan.state !== 'running' &&
                                       window.graspsim.state.grasps.length > 0, null, { timeout: 150000 });
      const s = await stateOf(page);
      assert.equal(s.plan.state, 'done', s.plan.error);
      assert.equal(s.plan.grasps, Number(pairSamples));
      console.log(`pairs: ${s.plan.summary.samples} pairs, ${s.plan.usable} usable, best epsilon ${s.plan.best_epsilon}`);
      await page.locator('#grasps tbody tr').first().click();
      await page.waitForFunction(() => window.graspsim.state.selected && window.graspsim.state.selected.pair, null, { timeout: 30000 });
      const g = (await stateOf(page)).selected;
      assert.equal(g.id, s.grasps[0].id);
      assert.equal((await stateOf(page)).hands, 2);
      assert.ok(g.pair.second.palm_pose.position[0] < 0 && g.pair.first.palm_pose.position[0] > 0);
      assert.match(await page.locator('#grasp-detail').textContent(), /pair of first-hand sample \d+ and second-hand sample \d+/);
      assert.equal(await page.locator('#shake').isDisabled(), false);  // a pair is shaken with both hands
      await shot(page, 'pair');
      // the pair's two skins (82k triangles, 8-15 s in software WebGL) only when the screenshots
      // are kept (the README's): the one-hand skin step above and serve_tests_slow cover them
      if (!process.env.GRASPSIM_SCREENSHOTS) return;
      const started = Date.now();
      await page.locator('#skin').check();
      await page.waitForFunction(() => window.graspsim.state.look === 'skin', null, { timeout: 60000 });
      console.log(`pair skin: ${(await stateOf(page)).handTriangles} triangles, shown after ${Date.now() - started} ms`);
      await shot(page, 'pair_skin');
    });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    server.child.removeAllListeners('exit');
    server.child.kill('SIGINT');
    fs.rmSync(twoOut, { recursive: true, force: true });
  }
});
