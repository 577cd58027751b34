// Shared helpers of the browser tests: environment, skip (exit 77; 1 in CI), Chromium launch, free ports,
// child processes, and pixel statistics of a PNG computed in the browser (independent of the
// page under test).
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';

export const SKIP = 77;

export const env = {
  hils: process.env.HILS_BIN || '',
  source: process.env.HILS_SOURCE_DIR || path.resolve(import.meta.dirname, '../..'),
  artifacts: process.env.HILS_WEB_ARTIFACTS || path.join(os.tmpdir(), 'hils-web-artifacts'),
  chromium: process.env.HILS_CHROMIUM || '/usr/bin/chromium',
  python: process.env.HILS_PYTHON || '/usr/bin/python3',
};

export function log(...a) {
  console.log(`[${new Date().toISOString().slice(11, 23)}]`, ...a);
}

/// A missing tool: a skip (77) on a developer's machine, a failure in CI (CI=true), where
/// scripts/setup.sh must have installed it.
export function skip(why) {
  console.log(`SKIP: missing dependency: ${why}`);
  if (process.env.CI === 'true') {
    console.error('FAIL: CI=true, and in CI a missing tool fails (scripts/setup.sh installs it)');
    process.exit(1);
  }
  process.exit(SKIP);
}

export function fail(why) {
  console.error(`FAIL: ${why}`);
  process.exitCode = 1;
}

/// Imports playwright-core and checks chromium (skips without either); fails without hils.
export async function requireTools({ hils = true } = {}) {
  if (!fs.existsSync(env.chromium)) skip(`${env.chromium} not installed (apt-get install chromium)`);
  if (hils && !fs.existsSync(env.hils)) {
    console.error(`FAIL: hils binary not found (HILS_BIN=${env.hils})`);
    process.exit(1);
  }
  try {
    return (await import('playwright-core')).chromium;
  } catch (e) {
    skip(`playwright-core not installed in tests/web/node_modules (npm ci): ${e.message}`);
  }
}

/// Headless Debian Chromium as root on a closed network, software WebGL (SwiftShader).
/// playwright gives every launch a fresh, empty user-data-dir of its own.
export async function launch(chromium) {
  return chromium.launch({
    executablePath: env.chromium,
    headless: true,
    args: [
      '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--disable-dev-shm-usage',
      '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--ignore-gpu-blocklist',
    ],
    timeout: 30000,
  });
}

/// A free TCP port on 127.0.0.1 (bind 0, read, close).
export function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

/// Runs a command to completion; rejects with its output on a non-zero exit.
export function run(cmd, args, { cwd = env.source, timeoutMs = 120000, input } = {}) {
  return new Promise((resolve, reject) => {
    const p = spawn(cmd, args, { cwd, stdio: ['pipe', 'pipe', 'pipe'] });
    let out = '', err = '';
    p.stdout.on('data', (d) => (out += d));
    p.stderr.on('data', (d) => (err += d));
    const timer = setTimeout(() => p.kill('SIGKILL'), timeoutMs);
    p.on('error', reject);
    p.on('close', (code, sig) => {
      clearTimeout(timer);
      if (code === 0) resolve({ out, err });
      else reject(new Error(`${cmd} ${args.join(' ')}: exit ${code ?? sig}\n${out}\n${err}`));
    });
    if (input !== undefined) p.stdin.end(input);
    else p.stdin.end();
  });
}

/// Starts a long-running child; returns {proc, output(), stop()}.
export function start(cmd, args, { cwd = env.source } = {}) {
  const proc = spawn(cmd, args, { cwd, stdio: ['ignore', 'pipe', 'pipe'] });
  let text = '';
  proc.stdout.on('data', (d) => (text += d));
  proc.stderr.on('data', (d) => (text += d));
  let exited = null;
  proc.on('exit', (code, sig) => (exited = code ?? sig));
  return {
    proc,
    output: () => text,
    exited: () => exited,
    async stop() {
      if (exited !== null) return;
      proc.kill('SIGTERM');
      const t = setTimeout(() => proc.kill('SIGKILL'), 5000);
      await new Promise((r) => (exited !== null ? r() : proc.once('exit', r)));
      clearTimeout(t);
    },
  };
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/// Polls fn() until it returns a truthy value or timeoutMs passes (then throws with what).
/// A thrown error counts as "not yet", except one with .fatal set, which ends the wait.
export async function until(fn, what, timeoutMs = 15000, everyMs = 100) {
  const t0 = Date.now();
  let last;
  while (Date.now() - t0 < timeoutMs) {
    try {
      last = await fn();
      if (last) return last;
    } catch (e) {
      if (e.fatal) throw e;
      last = e.message;
    }
    await sleep(everyMs);
  }
  throw new Error(`timed out after ${timeoutMs} ms waiting for ${what} (last: ${last})`);
}

/// Runs `fn` in a blank page of its own (so the page under test cannot influence it) with the
/// PNGs as base64 strings; in there `window.loadPng(b64)` decodes one into RGBA bytes
/// ({width, height, data}).
async function inPngPage(browser, fn, pngs) {
  const page = await browser.newPage();
  try {
    await page.evaluate(() => {
      window.loadPng = async (b64) => {
        const img = new Image();
        img.src = `data:image/png;base64,${b64}`;
        await img.decode();
        const c = document.createElement('canvas');
        c.width = img.width;
        c.height = img.height;
        const g = c.getContext('2d');
        g.drawImage(img, 0, 0);
        return { width: c.width, height: c.height, data: g.getImageData(0, 0, c.width, c.height).data };
      };
    });
    return await page.evaluate(fn, pngs.map((p) => p.toString('base64')));
  } finally {
    await page.close();
  }
}

/// Pixel statistics of a PNG: size, number of distinct colours (RGB quantised to 5 bits) and the
/// fraction of pixels that differ from the most frequent colour (the background).
export async function pngStats(browser, png) {
  return inPngPage(browser, async ([b64]) => {
    const { width, height, data: d } = await window.loadPng(b64);
    const counts = new Map();
    for (let i = 0; i < d.length; i += 4) {
      const k = ((d[i] >> 3) << 10) | ((d[i + 1] >> 3) << 5) | (d[i + 2] >> 3);
      counts.set(k, (counts.get(k) || 0) + 1);
    }
    let top = 0;
    for (const v of counts.values()) top = Math.max(top, v);
    const n = d.length / 4;
    return { width, height, colours: counts.size, nonBackground: 1 - top / n };
  }, [png]);
}

/// Fraction of pixels that differ (any channel by > 8) between two equal-size PNGs.
export async function pixelChange(browser, a, b) {
  return inPngPage(browser, async ([a64, b64]) => {
    const x = (await window.loadPng(a64)).data, y = (await window.loadPng(b64)).data;
    if (x.length !== y.length) return 1;
    let n = 0;
    for (let i = 0; i < x.length; i += 4) {
      if (Math.abs(x[i] - y[i]) > 8 || Math.abs(x[i + 1] - y[i + 1]) > 8 ||
        Math.abs(x[i + 2] - y[i + 2]) > 8) ++n;
    }
    return n / (x.length / 4);
  }, [a, b]);
}

export function artifactDir(name) {
  const d = path.join(env.artifacts, name);
  fs.mkdirSync(d, { recursive: true });
  return d;
}
