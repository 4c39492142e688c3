// A Vite app imports the package by name; `vite build` bundles the JS and
// emits the wasm as an asset.
import * as polyddg from "polyddg";
import { check } from "../check.js";
import objUrl from "../spot_quadrangulated.obj?url";

const text = await (await fetch(objUrl)).text();
window.__result = await check(polyddg, text).catch((e) => ({ failed: String((e && e.stack) || e) }));
