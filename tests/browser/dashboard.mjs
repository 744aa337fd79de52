// Browser test of the dashboard against a real campaign run by the real solver:
//   node dashboard.mjs FSIDOE FSI_SOLVE
// `fsidoe run --no-serve` runs a quick campaign while `fsidoe serve` serves the same store (the scheduler
// writes, the server only reads); headless chromium opens the dashboard and must see the progress advance
// to done without a reload, the design plot hold every point, the surrogate's contour map and the scaling
// plots hold data, and a point's C_T(t); then cancels the campaign with the token `fsidoe token` prints.
// Screenshots land in the test's temporary directory, printed at the end.
import {spawn, spawnSync} from 'node:child_process';
import {existsSync, mkdtempSync, rmSync, statSync, writeFileSync} from 'node:fs';
import {tmpdir} from 'node:os';
import {join, resolve} from 'node:path';
import {chromium} from 'playwright-core';

const [fsidoeArg, solverArg] = process.argv.slice(2);
if (!fsidoeArg || !solverArg) {
  console.error('usage: node dashboard.mjs FSIDOE FSI_SOLVE');
  process.exit(2);
}
// The children run in the temporary directory: relative paths are taken from here first.
const fsidoe = resolve(fsidoeArg);
const solver = resolve(solverArg);
const started = Date.now();
const directory = mkdtempSync(join(tmpdir(), 'fsidoe-browser-'));
const db = join(directory, 'fsidoe.db');
const campaignFile = join(directory, 'browser-quick.json');
// 18 points of about 0.3 s each, one at a time: long enough to watch even when chromium starts slowly,
// short enough for the 60 s budget.
const TRAINING = 16;
const TEST = 2;
const TOTAL = TRAINING + TEST;
writeFileSync(campaignFile, JSON.stringify({
  name: 'browser-quick',
  case: 'plunging_airfoil',
  fixed: {Re: 9000, rho_star: 7.8, h_a_star: 0.194, nu: 0.3, E_star: 2.1e10},
  variables: [
    {name: 'St', min: 0.075, max: 0.4, scale: 'linear'},
    {name: 'h_s_star', min: 5.6e-4, max: 4.23e-3, scale: 'log'}
  ],
  design: {method: 'fccd', training_points: TRAINING, test_points: TEST, seed: 1},
  solver: {
    fluid: {model: 'panel2d', panels: 20},
    structure: {model: 'beam', elements: 10},
    coupling: {method: 'iqn-ils', tolerance: 1e-6, max_iterations: 200},
    time: {cycles: 1, steps_per_cycle: 40, average_last_cycles: 1},
    ranks: 1,
    timeout_s: 60,
  },
  objectives: ['thrust', 'bending_deg', 'twist_deg', 'n_fsi'],
  // Retries: fsi-solve here crashes (SIGSEGV) on about one point in thirty, not reproducibly; the
  // scheduler's retry of crashed attempts is what makes such a campaign complete.
  executor: {backend: 'local', slots: 1, retries: 3},
}));

const children = [];
function start(args) {
  const child = spawn(fsidoe, args, {cwd: directory, stdio: ['ignore', 'pipe', 'pipe']});
  child.output = '';
  child.stdout.on('data', (d) => {
    child.output += d;
  });
  child.stderr.on('data', (d) => {
    child.output += d;
  });
  child.exited = new Promise((done) => {
    child.on('exit', (code) => done(code));
    child.on('error', (error) => {
      child.output += String(error);
      done(-1);
    });
  });
  children.push(child);
  return child;
}

async function until(what, predicate, timeoutMs) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const value = await predicate();
    if (value) return value;
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 50));
  }
}

let browser;
let failed = false;
try {
  // Chromium first: its start-up would otherwise eat the campaign's first seconds.
  // A fresh profile in the temporary directory (playwright passes it as --user-data-dir).
  browser = await chromium.launchPersistentContext(join(directory, 'chromium-profile'), {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: {width: 1400, height: 1100},
    args: [
      '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'
    ],
  });
  const page = browser.pages()[0] || (await browser.newPage());
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  page.on('console', (m) => {
    if (m.type() === 'error') pageErrors.push(m.text());
  });
  page.on('response', (r) => {
    if (r.status() >= 400) pageErrors.push(`${r.status()} for ${r.url()}`);
  });
  // Nothing may come from outside the server: no CDN, no internet.
  const foreign = [];
  page.on('request', (r) => {
    if (!r.url().startsWith('http://127.0.0.1:')) foreign.push(r.url());
  });

  const run = start(['run', campaignFile, '--db', db, '--solver', solver, '--no-serve']);
  await until('the store', () => existsSync(db), 20000);
  const serve = start(['serve', '--db', db, '--port', '0']);
  const url = await until('the server', () => (serve.output.match(/serving (http:\/\/\S+)/) || [])[1], 20000);

  await page.goto(url);
  await page.evaluate(() => {
    window.notReloaded = true;
  });
  await page.waitForSelector('#connection[data-state="live"]', {timeout: 10000});
  await page.waitForSelector(`#progress-text[data-total="${TOTAL}"]`, {timeout: 20000});

  // Watch the done count: it must take several values on the way, all in this one page load, until every
  // point has finished (a failed one fails the test below, with fsidoe's output).
  const seen = new Set();
  await until('every point finished on the page', async () => {
    const [done, finished] =
        await page.$eval('#progress-text', (e) => [e.dataset.done, e.dataset.finished].map(Number));
    seen.add(done);
    return finished === TOTAL;
  }, 40000);
  if (!(await page.evaluate(() => window.notReloaded === true))) throw new Error('the page reloaded');
  if (seen.size < 2) throw new Error(`progress did not advance live: saw done = ${[...seen].join(', ')}`);
  console.log(`done counts seen live: ${[...seen].sort((a, b) => a - b).join(' ')}`);
  const runCode = await run.exited;
  if (runCode !== 0) throw new Error(`fsidoe run exited ${runCode}:\n${run.output}`);

  // The table and the design plot follow the progress bar by one refresh.
  await page
      .waitForFunction(
          (total) => {
            const states = [...document.querySelectorAll('#points tbody tr')].map((r) => r.dataset.state);
            return states.length === total && states.every((s) => s === 'done');
          },
          TOTAL, {timeout: 5000})
      .catch(async () => {
        const states = await page.$$eval('#points tbody tr', (rows) => rows.map((r) => r.dataset.state));
        throw new Error(`table states: ${states}`);
      });
  const designPoints = await page.$eval('#design-plot', (e) => e.data.reduce((n, t) => n + t.x.length, 0));
  if (designPoints !== TOTAL) throw new Error(`the design plot shows ${designPoints} points`);
  const axisType = await page.$eval('#design-plot', (e) => e.layout.yaxis.type);
  if (axisType !== 'log') throw new Error(`h_s_star is log-scaled, the plot's axis is ${axisType}`);
  // The surrogate's contour map over the full grid with the done training points, and both scaling laws
  // fitted (the analysis refreshes as points finish: wait for the one after the last point).
  await page.waitForFunction((training) => {
    const plot = document.getElementById('surrogate-plot');
    const contour = plot.data && plot.data.find((t) => t.type === 'contour');
    const train = plot.data && plot.data.find((t) => t.name === 'train');
    return contour && contour.z.length === 30 && contour.z[0].length === 30 && train &&
        train.x.length === training;
  }, TRAINING, {timeout: 15000});
  const members = await page.$$eval('#surrogate-members tbody tr', (rows) => rows.length);
  if (members !== 8) throw new Error(`the surrogate lists ${members} members`);
  await page.waitForFunction(
      (total) => ['scaling-thrust', 'scaling-coupling'].every((id) => {
        const plot = document.getElementById(id);
        return plot.data && plot.data.length === 2 && plot.data[0].x.length === total &&
            plot.layout.xaxis.type === 'log';
      }),
      TOTAL, {timeout: 15000});
  await page.screenshot({path: join(directory, 'campaign.png'), fullPage: true});

  await page.click('#points tbody tr[data-point="p0001"]');
  await page.waitForFunction(() => {
    const plot = document.getElementById('history-plot');
    return plot.data && plot.data.some((t) => t.name === 'C_T' && t.y.length > 10);
  }, null, {timeout: 10000});
  const outcomes = await page.$$eval('#attempts tbody tr', (rows) => rows.map((r) => r.cells[1].textContent));
  if (outcomes.length < 1 || outcomes[outcomes.length - 1] !== 'done')
    throw new Error(`p0001's attempts: ${outcomes.join(', ')}`);
  await page.screenshot({path: join(directory, 'point.png'), fullPage: true});

  if (foreign.length > 0) throw new Error(`requests outside the server: ${foreign.join(', ')}`);

  // The writing endpoints with the token `fsidoe token` prints: the one the server created beside the
  // store, owner-only.
  const mode = statSync(`${db}.token`).mode & 0o777;
  if (mode !== 0o600) throw new Error(`the token file has mode ${mode.toString(8)}`);
  const token = spawnSync(fsidoe, ['token', '--db', db], {encoding: 'utf8'}).stdout.trim();
  if (!/^[0-9a-f]{64}$/.test(token)) throw new Error(`fsidoe token printed "${token}"`);
  const cancel = `${url}/api/campaigns/browser-quick/cancel`;
  const refused = await fetch(cancel, {method: 'POST'});
  if (refused.status !== 401) throw new Error(`cancel without the token: ${refused.status}`);
  const cancelled = await fetch(cancel, {method: 'POST', headers: {Authorization: `Bearer ${token}`}});
  const body = await cancelled.json();
  if (cancelled.status !== 200 || body.state !== 'cancelled')
    throw new Error(`cancel: ${JSON.stringify(body)}`);
  if (pageErrors.length > 0) throw new Error(`errors in the page: ${pageErrors.join('; ')}`);
  console.log(
      `dashboard test passed in ${((Date.now() - started) / 1000).toFixed(1)} s; screenshots: ${directory}`);
} catch (error) {
  failed = true;
  console.error(`FAILED: ${error.message}`);
  for (const child of children)
    console.error(`--- fsidoe ${child.spawnargs.slice(1, 2)} output:\n${child.output}`);
} finally {
  if (browser) await browser.close();
  for (const child of children)
    if (child.exitCode === null) child.kill('SIGTERM');
  await Promise.all(children.map((c) => c.exited));
  // The screenshots stay as the test's artefacts; the store and the runs go.
  for (const name of ['fsidoe.db', 'fsidoe.db-wal', 'fsidoe.db-shm', 'runs', 'chromium-profile'])
    rmSync(join(directory, name), {recursive: true, force: true});
}
process.exit(failed ? 1 : 0);
