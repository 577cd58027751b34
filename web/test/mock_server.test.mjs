// The development mock (web/dev/mock_server.mjs) survives hostile paths, `npm test`.
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import net from 'node:net';
import { fileURLToPath } from 'node:url';

const here = fileURLToPath(new URL('.', import.meta.url));

function freePort() {
  return new Promise((resolve) => {
    const s = net.createServer().listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

test('a bad percent escape is a 400 and the mock keeps serving', async () => {
  const port = await freePort();
  const child = spawn(process.execPath, [`${here}../dev/mock_server.mjs`, '--port', String(port), '--root', here], {
    stdio: ['ignore', 'pipe', 'inherit'],
  });
  try {
    await new Promise((resolve, reject) => {
      child.stdout.on('data', (d) => String(d).includes('mock gateway on') && resolve());
      child.on('exit', (code) => reject(new Error(`mock exited ${code}`)));
    });
    const bad = await fetch(`http://127.0.0.1:${port}/%zz`);
    assert.equal(bad.status, 400);
    const info = await fetch(`http://127.0.0.1:${port}/api/info`);
    assert.equal(info.status, 200);
    assert.ok((await info.json()).registers.length > 0);
  } finally {
    child.kill();
  }
});
