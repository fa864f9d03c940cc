// End-to-end tests of the page, in the system Chromium (never a downloaded browser).
// Run from the repository root: npm run test:e2e
// Needs the WASM module (web/generated/, cmake build/wasm) and the built-in characters
// (public/characters/, `build/native/spheremorph generate public/characters`).
import { defineConfig } from '@playwright/test';

const PORT = 5317;

export default defineConfig({
  testDir: '.',
  testMatch: '*.spec.js',
  timeout: 45_000,
  expect: { timeout: 15_000 },
  fullyParallel: false,
  workers: 2,
  reporter: [['list']],
  outputDir: '../../test-results',
  use: {
    baseURL: `http://localhost:${PORT}/`,
    viewport: { width: 1280, height: 760 },
    // The page then starts with its clips paused: software WebGL has less to draw, and bones stay
    // where they were measured. A test that needs motion presses Play.
    reducedMotion: 'reduce',
    launchOptions: {
      executablePath: '/usr/bin/chromium',
      args: ['--no-sandbox', '--enable-unsafe-swiftshader'],
    },
    trace: 'retain-on-failure',
  },
  webServer: {
    command: `node node_modules/.bin/vite --config web/vite.config.js --port ${PORT} --strictPort --bypass-lock`,
    cwd: '../..',
    url: `http://localhost:${PORT}/`,
    reuseExistingServer: false,
    timeout: 60_000,
    stdout: 'ignore',
    stderr: 'pipe',
  },
});
