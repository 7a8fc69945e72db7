// The nlbtc serve page in Debian's headless chromium, used the way a new team
// member would: type a mission, see the read-back and the tree (checked
// against the XML), hit an error and click its fix, copy and download the XML
// (compared with `nlbtc FILE --emit xml`), keyboard only, history, a tablet
// width, a 30-node tree, and a quoted "<script>" that must stay text. The
// microphone button end to end: Chromium's fake capture device plays a command
// synthesized here with espeak-ng and sox; the words must land in the box,
// uncompiled, and compile to the tree `nlbtc` gives the typed words. A second
// server started with --no-speech must show the button disabled, saying why.
//
//   node tests/web/page_test.mjs --url http://127.0.0.1:PORT/ --nlbtc build/nlbtc --out DIR
//
// Screenshots go to DIR; exits 1 on the first failed check.
import { execFileSync, spawn } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import puppeteer from "puppeteer-core";

const args = Object.fromEntries(
  process.argv.slice(2).reduce((pairs, a, i, all) => (a.startsWith("--") ? [...pairs, [a.slice(2), all[i + 1]]] : pairs), []));
const url = args.url;
const nlbtc = path.resolve(args.nlbtc || "build/nlbtc");
const out = path.resolve(args.out || fs.mkdtempSync(path.join(os.tmpdir(), "nlbtc-web-")));
const chromium = args.chromium || "/usr/bin/chromium";
if (!url) {
  console.error("usage: node page_test.mjs --url http://127.0.0.1:PORT/ [--nlbtc build/nlbtc] [--out DIR]");
  process.exit(2);
}
fs.mkdirSync(out, { recursive: true });

let checks = 0;
function check(condition, what, detail = "") {
  checks++;
  if (!condition) {
    console.error(`FAIL: ${what}${detail ? "\n  " + detail : ""}`);
    throw new Error(what);
  }
  console.log(`ok ${checks} - ${what}`);
}

const MISSION = [
  'say "starting the mission"',
  "dive 2 m then go forward 6 feet",
  'find the orange buoy, otherwise say "no orange buoy"',
  "search: yaw 45 units then find the red buoy",
  "run search twice",
].join("\n");

// What the fake microphone says: espeak-ng's Klatt voice (PocketSphinx hears it best), at 48 kHz as a laptop
// records (the page downsamples to 16 kHz), with silence around it so the page's pause detector ends it.
const SPOKEN = "dive two meters then turn left ninety degrees";
const SPOKEN_COMMAND = "dive 2 meters then turn left 90 degrees";
const spokenWav = path.join(out, "spoken.wav");
execFileSync("espeak-ng", ["-v", "en-us+klatt2", "-s", "150", "-w", path.join(out, "espeak.wav"), SPOKEN]);
execFileSync("sox", ["-q", path.join(out, "espeak.wav"), "-r", "48000", "-c", "1", "-b", "16", spokenWav, "pad", "0.5", "2.5"]);

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "nlbtc-chromium-"));
const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  userDataDir,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--no-proxy-server", "--disable-dev-shm-usage",
         // The microphone: allowed without asking, and playing spokenWav once (%noloop) from when it opens.
         "--use-fake-ui-for-media-stream", "--use-fake-device-for-media-stream",
         `--use-file-for-fake-audio-capture=${spokenWav}%noloop`, "--autoplay-policy=no-user-gesture-required"],
});

// Waits until the page shows the answer to the newest request.
async function compiled(page) {
  await page.waitForFunction(() => {
    const c = document.body.dataset.compiled;
    return c !== undefined && c === String(window.__expected ?? c);
  }, { timeout: 15000 });
  await page.waitForFunction(() => document.getElementById("status").textContent !== "compiling\u2026", { timeout: 15000 });
}

async function typeInto(page, text, { enter = true } = {}) {
  await page.click("#commands", { clickCount: 3 });
  await page.evaluate(() => { const b = document.getElementById("commands"); b.value = ""; b.dispatchEvent(new Event("input")); });
  const before = await page.evaluate(() => Number(document.body.dataset.compiled || 0));
  const lines = text.split("\n");
  for (let k = 0; k < lines.length; k++) {
    await page.keyboard.type(lines[k], { delay: 0 });
    if (k + 1 < lines.length) await page.keyboard.down("Shift"), await page.keyboard.press("Enter"), await page.keyboard.up("Shift");
  }
  if (enter) await page.keyboard.down("Control"), await page.keyboard.press("Enter"), await page.keyboard.up("Control");
  await page.waitForFunction((n) => Number(document.body.dataset.compiled || 0) > n, { timeout: 15000 }, before);
  await compiled(page);
}

// Each drawn tree's nodes in pre-order against the XML's elements of that BehaviorTree.
async function pictureMatchesXml(page) {
  return page.evaluate(() => {
    const xml = new DOMParser().parseFromString(document.getElementById("xml").textContent, "application/xml");
    const problems = [];
    const trees = [...xml.querySelectorAll("root > BehaviorTree")];
    const svgs = [...document.querySelectorAll("#tree svg[data-tree]")];
    if (trees.length !== svgs.length) problems.push(`${trees.length} trees in the XML, ${svgs.length} drawn`);
    for (const tree of trees) {
      const svg = document.querySelector(`#tree svg[data-tree="${tree.getAttribute("ID")}"]`);
      if (!svg) { problems.push("tree " + tree.getAttribute("ID") + " not drawn"); continue; }
      const want = [];
      (function walk(e) {
        const ports = [...e.attributes].filter((a) => a.name !== "ID" && !a.name.startsWith("_")).map((a) => a.name + " = " + a.value);
        const name = ["Action", "Condition", "Control", "Decorator"].includes(e.tagName) ? e.getAttribute("ID")
                   : e.tagName === "SubTree" ? e.getAttribute("ID") : e.tagName;
        want.push(name + (ports.length ? " [" + ports.join(", ") + "]" : ""));
        [...e.children].forEach(walk);
      })(tree.firstElementChild);
      const drawn = [...svg.querySelectorAll("g.node")].map((g) => {
        const ports = [...g.querySelectorAll("text.port")].map((t) => t.textContent);
        return g.dataset.name + (ports.length ? " [" + ports.join(", ") + "]" : "");
      });
      if (JSON.stringify(want) !== JSON.stringify(drawn))
        problems.push(`tree ${tree.getAttribute("ID")}: XML ${JSON.stringify(want)} vs drawn ${JSON.stringify(drawn)}`);
      const edges = svg.querySelectorAll("path.edge").length;
      if (edges !== want.length - 1) problems.push(`tree ${tree.getAttribute("ID")}: ${edges} edges for ${want.length} nodes`);
    }
    return problems;
  });
}

let failed = false;
try {
  const context = browser.defaultBrowserContext();
  await context.overridePermissions(new URL(url).origin, ["clipboard-read", "clipboard-write", "clipboard-sanitized-write"]);
  const page = await browser.newPage();
  await page.setViewport({ width: 1440, height: 1000 });
  const pageErrors = [];
  page.on("pageerror", (e) => pageErrors.push(String(e)));
  // A 422 of api/transcribe (no words in a recording) is an answer the page shows, not a script error.
  const expectedRefusal = (m) => m.text().startsWith("Failed to load resource: the server responded with a status of 422") &&
    (m.location().url || "").endsWith("/api/transcribe");
  page.on("console", (m) => { if (m.type() === "error" && !expectedRefusal(m)) pageErrors.push(m.text()); });
  const downloads = path.join(out, "downloads");
  fs.rmSync(downloads, { recursive: true, force: true });
  fs.mkdirSync(downloads, { recursive: true });
  const cdp = await page.createCDPSession();
  await cdp.send("Browser.setDownloadBehavior", { behavior: "allow", downloadPath: downloads });

  // ---- first render ----
  const started = Date.now();
  await page.goto(url, { waitUntil: "load" });
  await page.waitForSelector("body[data-ready='1']");
  const readyMs = Date.now() - started;
  // Chromium records the paint entry after the frame reaches the screen, which on a loaded machine can come after
  // the page's own ready mark: wait for it (10 s) rather than read it once.
  await page.waitForFunction(() => performance.getEntriesByName("first-contentful-paint").length > 0, { timeout: 10000 })
    .catch(() => {});
  const paint = await page.evaluate(() => {
    const fcp = performance.getEntriesByName("first-contentful-paint")[0];
    return { fcp: fcp ? fcp.startTime : null, dom: performance.getEntriesByType("navigation")[0].domContentLoadedEventEnd };
  });
  console.log(`# first render: first-contentful-paint ${paint.fcp?.toFixed(0)} ms, DOMContentLoaded ${paint.dom.toFixed(0)} ms, ready ${readyMs} ms`);
  // Reported, not asserted: speed is measured, never a pass/fail condition (a loaded machine is slower).
  check(paint.fcp !== null, "the page painted");
  check(await page.evaluate(() => document.activeElement.id) === "commands", "the command box has the focus at load");
  await page.waitForFunction(() => document.querySelectorAll("#actions details").length > 0);
  const schema = await (await fetch(new URL("api/schema", url))).json();
  check(await page.$$eval("#actions details", (d) => d.length) === schema.actions.length,
        "the side panel lists every action of the schema");
  check((await page.$eval("#actions", (e) => e.textContent)).includes("Move"), "the side panel names Move and its ports");

  // ---- a mission typed: read-back, tree, XML ----
  const firstMs = Date.now();
  await typeInto(page, MISSION);
  const answer = await (await fetch(new URL("api/compile", url), {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify({ text: MISSION }) })).json();
  console.log(`# typed mission compiled and drawn in ${Date.now() - firstMs} ms (typing included)`);
  check(answer.ok, "the mission compiles", JSON.stringify(answer.diagnostics));
  check(await page.$eval("#readback", (e) => e.textContent) === answer.text, "the read-back is the server's --emit text");
  check((await page.$eval("#xml", (e) => e.textContent)) === answer.xml, "the XML panel shows the compiled XML");
  const mismatch = await pictureMatchesXml(page);
  check(mismatch.length === 0, "every drawn tree has the XML's nodes, in order, with their values", mismatch.join("\n  "));
  check(await page.$$eval("#tree svg", (s) => s.length) === answer.tree.trees.length, "one diagram per BehaviorTree");
  await page.screenshot({ path: path.join(out, "mission.png"), fullPage: true });

  // ---- history: a mission that compiled on Enter is kept, and survives a reload ----
  const stored = await page.evaluate(() => JSON.parse(localStorage.getItem("nlbtc.history") || "[]"));
  check(stored.length >= 1 && stored[0].text === MISSION, "the compiled mission is in this session's history");

  // ---- copy and download ----
  await page.click("#copy");
  const clipboard = await page.evaluate(() => navigator.clipboard.readText());
  check(clipboard === answer.xml, "copy puts the XML on the clipboard");
  await page.click("#download");
  const file = path.join(downloads, "mission.xml");
  for (let k = 0; k < 100 && !fs.existsSync(file); k++) await new Promise((r) => setTimeout(r, 50));
  check(fs.existsSync(file), "download saves mission.xml");
  const missionFile = path.join(out, "mission.txt");
  fs.writeFileSync(missionFile, MISSION + "\n");
  const cli = execFileSync(nlbtc, [missionFile, "--emit", "xml"], { encoding: "utf8" });
  check(fs.readFileSync(file, "utf8") === cli, "the downloaded mission.xml is byte for byte `nlbtc FILE --emit xml`");

  // ---- an error on its words, and its fix clicked ----
  await typeInto(page, "go to the gaol then mvoe forward 2 m");
  const marks = await page.$$eval("#backdrop mark", (m) => m.map((e) => [e.className, e.textContent]));
  check(JSON.stringify(marks) === JSON.stringify([["error", "gaol"], ["warning", "mvoe"]]),
        "the error and the warning underline their words", JSON.stringify(marks));
  const problems = await page.$$eval("#diagnostics li", (l) => l.map((e) => e.textContent));
  check(problems.some((p) => p.includes('cannot understand "go to the gaol"')), "the message is beside the words", problems.join(" | "));
  check((await page.$eval("#readback", (e) => e.textContent)).startsWith("Nothing to read back"), "no blank page: the read-back says why");
  await page.screenshot({ path: path.join(out, "error.png"), fullPage: true });
  const before = await page.evaluate(() => Number(document.body.dataset.compiled));
  await page.click('#diagnostics button.fix[aria-label="fix: gaol \u2192 goal"]');
  await page.waitForFunction((n) => Number(document.body.dataset.compiled) > n, {}, before);
  await compiled(page);
  check(await page.$eval("#commands", (b) => b.value) === "go to the goal then mvoe forward 2 m", "clicking the fix rewrites the word");
  check(await page.$eval("#status", (e) => e.textContent) === "compiled: 1 tree", "after the fix it compiles");
  check((await page.$eval("#readback", (e) => e.textContent)) === '1. perform the goal task\n2. move forward 2 m (x = +2)\n',
        "the read-back of the fixed command");

  // ---- keyboard only: Tab to the warning's fix, Enter applies it ----
  await page.focus("#commands");
  let reached = false;
  for (let k = 0; k < 12 && !reached; k++) {
    await page.keyboard.press("Tab");
    reached = await page.evaluate(() => document.activeElement.classList.contains("fix"));
  }
  check(reached, "Tab from the box reaches the fix button");
  const beforeKey = await page.evaluate(() => Number(document.body.dataset.compiled));
  await page.keyboard.press("Enter");
  await page.waitForFunction((n) => Number(document.body.dataset.compiled) > n, {}, beforeKey);
  await compiled(page);
  check(await page.$eval("#commands", (b) => b.value) === "go to the goal then move forward 2 m", "Enter on the fix applies it");
  check(await page.$$eval("#backdrop mark", (m) => m.length) === 0, "no underline is left once fixed");
  await page.keyboard.down("Alt"); await page.keyboard.press("3"); await page.keyboard.up("Alt");
  check(await page.evaluate(() => document.activeElement.id) === "tree-title", "Alt+3 jumps to the tree");

  // ---- an example clicked; a quoted <script> stays text ----
  await page.click("#examples button");
  await compiled(page);
  check((await page.$eval("#commands", (b) => b.value)) === 'find the red buoy then say "found it"', "an example fills the box");
  await typeInto(page, 'say "<script>window.pwned=1</script><img src=x onerror=window.pwned=2>"');
  check(await page.evaluate(() => window.pwned === undefined && document.querySelectorAll("#tree img, #readback script").length === 0),
        "a quoted <script> is shown, never run");
  check((await page.$eval("#readback", (e) => e.textContent)).includes("<script>window.pwned=1</script>"), "the read-back shows it as text");

  // ---- 30 nodes stay readable: find, 26 steps, a fallback of two ----
  const long = Array.from({ length: 26 }, (_, k) => (k % 2 ? `say "step ${k}"` : `dive ${k + 1} m`)).join(" then ") +
    ', otherwise say "abort"';
  await typeInto(page, "find the red buoy then " + long.replace(", otherwise", " then find the gate, otherwise"));
  const big = await page.evaluate(() => {
    const svg = document.querySelector("#tree svg");
    return svg ? { nodes: svg.querySelectorAll("g.node").length, layout: svg.getAttribute("class"),
                   overlap: (() => { const r = [...svg.querySelectorAll("g.node > rect, g.node > polygon, g.node > a > rect")].map((e) => e.getBBox());
                     for (let i = 0; i < r.length; i++) for (let j = i + 1; j < r.length; j++) {
                       const a = r[i], b = r[j];
                       if (a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height) return true; }
                     return false; })() } : null;
  });
  check(big && big.nodes >= 30, "a long command draws all of its 30 nodes", JSON.stringify(big));
  check(big && !big.overlap, "no two boxes overlap", JSON.stringify(big));
  check((await pictureMatchesXml(page)).length === 0, "the long tree matches its XML too");
  await page.screenshot({ path: path.join(out, "long.png"), fullPage: true });

  // ---- the microphone: spoken words into the box, not compiled until asked ----
  check(await page.$eval("#mic", (b) => !b.disabled && b.getAttribute("aria-pressed") === "false" && b.textContent.trim() === "Speak"),
        "the microphone button is there, enabled, labelled Speak");
  await page.evaluate(() => { const b = document.getElementById("commands"); b.value = ""; b.dispatchEvent(new Event("input")); });
  await new Promise((r) => setTimeout(r, 400));  // the empty box's debounced compile
  await compiled(page);
  const compiledBefore = await page.evaluate(() => document.body.dataset.compiled);
  const speakMs = Date.now();
  await page.click("#mic");
  await page.waitForSelector('#mic[aria-pressed="true"]', { timeout: 10000 });
  check((await page.$eval("#mic-status", (e) => e.textContent)).startsWith("Listening"), "while recording the button is pressed and says so");
  await page.screenshot({ path: path.join(out, "mic-recording.png") });
  await page.waitForFunction(() => document.body.dataset.heard === "1", { timeout: 30000 });
  console.log(`# spoken command recorded (stopped at the pause) and heard in ${Date.now() - speakMs} ms`);
  const micStatus = await page.$eval("#mic-status", (e) => e.textContent);
  check(await page.$eval("#commands", (b) => b.value) === SPOKEN_COMMAND, "the words heard are put in the box", micStatus);
  check(micStatus.startsWith(`Heard \u201c${SPOKEN}\u201d (`), "the page says what it heard and how sure", micStatus);
  check(await page.$eval("#mic", (b) => b.getAttribute("aria-pressed") === "false" && b.textContent.trim() === "Speak"),
        "after recording the button is back to Speak");
  check(await page.evaluate(() => document.body.dataset.compiled) === compiledBefore &&
        (await page.$eval("#status", (e) => e.textContent)).startsWith("not compiled yet"), "nothing is compiled before the user confirms");
  await page.screenshot({ path: path.join(out, "mic-heard.png") });
  await page.focus("#commands");
  await page.keyboard.down("Control"); await page.keyboard.press("Enter"); await page.keyboard.up("Control");
  await page.waitForFunction((n) => document.body.dataset.compiled !== n, { timeout: 15000 }, compiledBefore);
  await compiled(page);
  const spokenFile = path.join(out, "spoken.txt");
  fs.writeFileSync(spokenFile, SPOKEN_COMMAND + "\n");
  check((await page.$eval("#xml", (e) => e.textContent)) === execFileSync(nlbtc, [spokenFile, "--emit", "xml"], { encoding: "utf8" }),
        "confirmed, the spoken command compiles to the tree of the typed words");
  check((await page.$eval("#readback", (e) => e.textContent)) === "1. dive 2 m (z = -2)\n2. turn left 90\u00b0 (yaw = +90)\n",
        "its read-back", await page.$eval("#readback", (e) => e.textContent));
  check((await pictureMatchesXml(page)).length === 0, "and its drawing matches the XML");

  // Escape discards a recording; one stopped before any words is refused as such, the box left alone.
  await page.click("#mic");
  await page.waitForSelector('#mic[aria-pressed="true"]', { timeout: 10000 });
  await page.keyboard.press("Escape");
  check(await page.$eval("#mic-status", (e) => e.textContent) === "Recording discarded." &&
        await page.$eval("#mic", (b) => b.getAttribute("aria-pressed")) === "false", "Escape discards the recording");
  await page.keyboard.down("Alt"); await page.keyboard.press("m"); await page.keyboard.up("Alt");
  await page.waitForSelector('#mic[aria-pressed="true"]', { timeout: 10000 });
  await page.keyboard.down("Alt"); await page.keyboard.press("m"); await page.keyboard.up("Alt");  // stop at once
  await page.waitForFunction(() => document.body.dataset.heard === "2", { timeout: 30000 });
  const refused = await page.$eval("#mic-status", (e) => ({ text: e.textContent, bad: e.classList.contains("bad") }));
  check(refused.bad && /^(No speech heard: the recording is silent|The recording is too short to hold a command \(\d+ ms\))\. Say it again, closer to the microphone\.$/.test(refused.text),
        "Alt+M starts and stops; a recording without words says so", refused.text);
  check(await page.$eval("#commands", (b) => b.value) === SPOKEN_COMMAND, "and leaves the box alone");

  // Unsure: the words are shown, not put in the box unless the user asks (the server's answer stubbed here;
  // transcribe_test checks the server's own).
  await page.setRequestInterception(true);
  const unsure = (request) => {
    if (request.url().endsWith("/api/transcribe")) {
      request.respond({ status: 422, contentType: "application/json", body: JSON.stringify({
        ok: false, hearing: "low_confidence", heard: "dive tree meters", command: "dive tree meters", confidence: 0.12,
        seconds: 1.5, error: "not sure what was said (confidence 12%, below 20%); say it again" }) });
    } else {
      request.continue();
    }
  };
  page.on("request", unsure);
  await page.click("#mic");
  await page.waitForSelector('#mic[aria-pressed="true"]', { timeout: 10000 });
  await page.click("#mic");
  await page.waitForFunction(() => document.body.dataset.heard === "3", { timeout: 30000 });
  page.off("request", unsure);
  await page.setRequestInterception(false);
  check(await page.$eval("#mic-status", (e) => e.textContent) ===
        "Not sure what was said: heard \u201cdive tree meters\u201d, only 12% sure. Say it again, or put it in the box anyway",
        "a low-confidence hearing says so", await page.$eval("#mic-status", (e) => e.textContent));
  check(await page.$eval("#commands", (b) => b.value) === SPOKEN_COMMAND, "and puts nothing in the box by itself");
  await page.screenshot({ path: path.join(out, "mic-unsure.png") });
  await page.click("#mic-status button");
  check(await page.$eval("#commands", (b) => b.value) === SPOKEN_COMMAND + "\ndive tree meters",
        "'put it in the box anyway' adds the words as a new line");

  // ---- a tablet, and a reload keeps the history ----
  await page.setViewport({ width: 820, height: 1180 });
  await page.reload({ waitUntil: "load" });
  await page.waitForSelector("body[data-ready='1']");
  check(await page.$$eval("#history li button", (b, mission) => b.map((e) => e.textContent).includes(mission), MISSION) === true,
        "after a reload the history lists the mission");
  const beforeHistory = await page.evaluate(() => Number(document.body.dataset.compiled || 0));
  await page.click("#history li button");
  await page.waitForFunction((n) => Number(document.body.dataset.compiled || 0) > n, {}, beforeHistory);
  await compiled(page);
  check(await page.evaluate(() => document.scrollingElement.scrollWidth <= window.innerWidth + 1), "no sideways scrolling at tablet width");
  check((await pictureMatchesXml(page)).length === 0, "the mission from history draws again");
  await page.screenshot({ path: path.join(out, "tablet.png"), fullPage: true });

  check(pageErrors.length === 0, "no script errors on the page", pageErrors.join("\n  "));

  // ---- a server without speech: the button is disabled and says why ----
  const quiet = spawn(nlbtc, ["serve", "--port", "0", "--no-speech"], { stdio: ["ignore", "pipe", "inherit"] });
  try {
    const quietUrl = await new Promise((resolve, reject) => {
      let said = "";
      quiet.stdout.on("data", (d) => {
        said += d;
        const m = said.match(/listening on (http:\/\/127\.0\.0\.1:\d+\/)/);
        if (m) resolve(m[1]);
      });
      quiet.on("exit", (code) => reject(new Error("nlbtc serve --no-speech exited " + code)));
    });
    await page.goto(quietUrl, { waitUntil: "load" });
    await page.waitForSelector("body[data-speech]");
    check(await page.$eval("#mic", (b) => b.disabled), "without speech the microphone button is disabled");
    check((await page.$eval("#mic-status", (e) => e.textContent)) ===
          "Speech input is not available: speech input was turned off (nlbtc serve --no-speech)", "and the page says why");
  } finally {
    quiet.kill("SIGTERM");
  }
  console.log(`# ${checks} checks passed; screenshots in ${out}`);
} catch (e) {
  failed = true;
  console.error(e.stack || String(e));
} finally {
  await browser.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
