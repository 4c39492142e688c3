// Shared by the browser and demo test runners: Chromium through playwright-core
// (the system's /usr/bin/chromium, never a downloaded browser), and a tiny
// named-check runner that reports ✔/✖ and counts failures.
import { chromium } from "playwright-core";

const baseArgs = ["--no-sandbox", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run"];

/** Launches headless Chromium with `extraArgs` (e.g. SwiftShader WebGL flags). */
export function launchChromium(extraArgs = ["--disable-gpu"]) {
  return chromium.launch({ executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium", args: [...baseArgs, ...extraArgs] });
}

/** `check(name, body)` runs one named check; `after(name)` runs after each (screenshots). */
export function checker(after = async () => {}) {
  let failures = 0;
  async function check(name, body) {
    try {
      await body();
      console.log(`✔ ${name}`);
    } catch (e) {
      failures++;
      console.log(`✖ ${name}\n${e.stack ?? e}`);
    }
    await after(name);
  }
  return { check, failures: () => failures };
}
