// The microphone button: records in the browser (getUserMedia -> AudioWorklet,
// or a ScriptProcessor where there is no worklet), builds a 16 kHz mono 16-bit
// WAV here, sends it to the server's recognizer (POST api/transcribe; nothing
// leaves this server), and puts the words heard in the command box for the
// user to check or edit. It never compiles them unasked. Recording stops on a
// second press, at a pause after speech, or at the time limit; Escape discards it.
"use strict";

(function () {
  const $ = (id) => document.getElementById(id);
  const button = $("mic"), label = $("mic-label"), clock = $("mic-time"), micStatus = $("mic-status");
  const RATE = 16000;           // what the recognizer hears
  const PAUSE_SECONDS = 1.2;    // a pause this long after speech ends the recording
  const MAX_SECONDS = 20;       // a spoken command is shorter
  let recording = null;         // the recording in progress
  let starting = false;         // waiting for the browser to open the microphone
  let answers = 0;              // transcriptions shown (the browser test waits on it)

  function say(text, kind, extra) {
    micStatus.replaceChildren(document.createTextNode(text));
    if (extra) micStatus.appendChild(extra);
    micStatus.className = "mic-status" + (kind ? " " + kind : "");
  }

  function showIdle() {
    button.setAttribute("aria-pressed", "false");
    button.classList.remove("recording");
    label.textContent = "Speak";
    clock.textContent = "";
    button.title = "Say a command (Alt+M); it is put in the box for you to check";
    button.style.setProperty("--level", "0%");
  }

  function unavailable(reason) {
    button.disabled = true;
    button.title = "speech input is not available: " + reason;
    say("Speech input is not available: " + reason, "off");
  }

  // ---- audio: downsampling and the WAV -------------------------------------
  // Windowed-sinc resampling (Hann window, 16 zero crossings) with the low-pass at
  // 8 kHz, so that 44.1/48 kHz audio does not alias (as src/speech/wav.cpp does).
  function downsample(input, fromRate, toRate) {
    if (fromRate === toRate) return input;
    const ratio = toRate / fromRate, cutoff = Math.min(1, ratio), half = 16, support = half / cutoff;
    const out = new Float32Array(Math.floor(input.length * ratio));
    for (let i = 0; i < out.length; i++) {
      const center = i / ratio;
      const first = Math.max(0, Math.ceil(center - support)), last = Math.min(input.length - 1, Math.floor(center + support));
      let sum = 0;
      for (let j = first; j <= last; j++) {
        const x = (j - center) * cutoff;
        const sinc = x === 0 ? 1 : Math.sin(Math.PI * x) / (Math.PI * x);
        sum += input[j] * sinc * (0.5 + 0.5 * Math.cos(Math.PI * x / half));
      }
      out[i] = sum * cutoff;
    }
    return out;
  }

  function wavBlob(samples, rate) {
    const view = new DataView(new ArrayBuffer(44 + samples.length * 2));
    const text = (at, s) => { for (let k = 0; k < s.length; k++) view.setUint8(at + k, s.charCodeAt(k)); };
    text(0, "RIFF"); view.setUint32(4, 36 + samples.length * 2, true); text(8, "WAVE");
    text(12, "fmt "); view.setUint32(16, 16, true); view.setUint16(20, 1, true); view.setUint16(22, 1, true);
    view.setUint32(24, rate, true); view.setUint32(28, rate * 2, true); view.setUint16(32, 2, true); view.setUint16(34, 16, true);
    text(36, "data"); view.setUint32(40, samples.length * 2, true);
    for (let i = 0; i < samples.length; i++) {
      const s = Math.max(-1, Math.min(1, samples[i]));
      view.setInt16(44 + i * 2, Math.round(s < 0 ? s * 32768 : s * 32767), true);
    }
    return new Blob([view.buffer], { type: "audio/wav" });
  }

  // ---- recording -------------------------------------------------------------
  function rms(block) {
    let energy = 0;
    for (let i = 0; i < block.length; i++) energy += block[i] * block[i];
    return Math.sqrt(energy / Math.max(1, block.length));
  }

  // A block of the microphone: kept, shown as the icon's fill, and watched for the pause after speech.
  function take(r, block) {
    if (recording !== r) return;
    r.blocks.push(block);
    r.frames += block.length;
    const level = rms(block);
    button.style.setProperty("--level", Math.round(Math.min(1, level * 4) * 100) + "%");
    r.noise = Math.min(r.noise, level);
    const loud = level > Math.max(0.01, 4 * r.noise);
    r.loudRun = loud ? r.loudRun + 1 : 0;
    if (r.loudRun >= 2) r.speaking = true;
    r.quiet = loud ? 0 : r.quiet + block.length / r.rate;
    const seconds = r.frames / r.rate;
    clock.textContent = ` (${seconds.toFixed(0)} s)`;  // seen, not read out every second (aria-hidden)
    if (r.speaking && r.quiet >= PAUSE_SECONDS) stop("pause");
    else if (seconds >= MAX_SECONDS) stop("limit");
  }

  async function start() {
    let stream;
    try {
      stream = await navigator.mediaDevices.getUserMedia({
        audio: { channelCount: 1, echoCancellation: false, noiseSuppression: false, autoGainControl: false } });
    } catch (e) {
      say(e.name === "NotAllowedError" ? "The browser may not use the microphone: allow it (the icon in the address bar), then press Speak again."
        : e.name === "NotFoundError" ? "No microphone found: plug one in, then press Speak again."
        : "Cannot record: " + e.message, "bad");
      return;
    }
    const context = new AudioContext();
    const source = context.createMediaStreamSource(stream);
    const r = { stream, context, source, node: null, blocks: [], frames: 0, rate: context.sampleRate,
                noise: Infinity, loudRun: 0, speaking: false, quiet: 0 };
    recording = r;
    try {
      if (context.audioWorklet) {
        await context.audioWorklet.addModule("recorder.js");
        r.node = new AudioWorkletNode(context, "nlbtc-recorder");
        r.node.port.onmessage = (e) => take(r, e.data);
      } else {
        r.node = context.createScriptProcessor(4096, 1, 1);
        r.node.onaudioprocess = (e) => take(r, new Float32Array(e.inputBuffer.getChannelData(0)));
      }
      source.connect(r.node);
      r.node.connect(context.destination);  // its output is silence; connected so that it is run
      await context.resume();
    } catch (e) {
      if (recording !== r) return;  // stopped (and released) while starting
      release(r);
      recording = null;
      say("Cannot record: " + e.message, "bad");
      return;
    }
    if (recording !== r) return;  // stopped while starting
    button.setAttribute("aria-pressed", "true");
    button.classList.add("recording");
    label.textContent = "Stop";
    button.title = "Stop recording (it also stops at a pause); Escape discards it";
    say("Listening\u2026 say the command; it stops at a pause, or press Stop.", "live");
  }

  function release(r) {
    for (const track of r.stream.getTracks()) track.stop();
    if (r.node) r.node.disconnect();
    r.source.disconnect();
    if (r.context.state !== "closed") r.context.close().catch(() => {});
  }

  async function stop(reason) {
    const r = recording;
    if (!r) return;
    recording = null;
    release(r);
    showIdle();
    if (reason === "cancel") {
      say("Recording discarded.", "");
      return;
    }
    const samples = new Float32Array(r.frames);
    let at = 0;
    for (const block of r.blocks) { samples.set(block, at); at += block.length; }
    const wav = wavBlob(downsample(samples, r.rate, RATE), RATE);
    say(`Recognizing ${(r.frames / r.rate).toFixed(1)} s of speech\u2026`, "live");
    button.disabled = true;
    let answer, body = null;
    try {
      answer = await fetch("api/transcribe", { method: "POST", headers: { "Content-Type": "audio/wav" }, body: wav });
    } catch (e) {
      button.disabled = false;
      say("Cannot reach the nlbtc server (" + e.message + "); is it still running?", "bad");
      return done();
    }
    button.disabled = false;
    try { body = await answer.json(); } catch (e) { /* not JSON: said below by its status */ }
    show(answer.status, body);
    done();
  }

  function done() { document.body.dataset.heard = String(++answers); }

  function percent(confidence) { return Math.round(confidence * 100) + "%"; }

  function show(status, body) {
    if (status === 200 && body.ok) {
      window.nlbtcPage.insertHeard(body.command);
      say(`Heard \u201c${body.heard}\u201d (${percent(body.confidence)} sure): check it in the box, then Ctrl+Enter or Compile.`, "good");
    } else if (body && body.hearing === "low_confidence") {
      const use = document.createElement("button");
      use.type = "button";
      use.className = "small";
      use.textContent = "put it in the box anyway";
      use.addEventListener("click", () => {
        window.nlbtcPage.insertHeard(body.command);
        say(`\u201c${body.heard}\u201d is in the box: check it, then Ctrl+Enter or Compile.`, "good");
      });
      say(`Not sure what was said: heard \u201c${body.heard}\u201d, only ${percent(body.confidence)} sure. Say it again, or `, "bad", use);
    } else if (body && (body.hearing === "silence" || body.hearing === "nothing_heard")) {
      say(body.error.charAt(0).toUpperCase() + body.error.slice(1) + ". Say it again, closer to the microphone.", "bad");
    } else {
      say(body && body.error ? body.error : "the server answered " + status, "bad");
    }
  }

  // ---- wiring ---------------------------------------------------------------
  button.addEventListener("click", async () => {
    if (recording) return stop("button");
    if (starting) return;  // a second press while the browser opens the microphone
    starting = true;
    try { await start(); } finally { starting = false; }
  });
  document.addEventListener("keydown", (e) => {
    if (recording && e.key === "Escape") {
      e.preventDefault();
      stop("cancel");
    } else if (e.altKey && !e.ctrlKey && (e.key === "m" || e.key === "M") && !button.disabled) {
      e.preventDefault();
      button.click();
    }
  });
  showIdle();
  if (!navigator.mediaDevices || !navigator.mediaDevices.getUserMedia) {
    unavailable("the browser lets a page use the microphone only over https or on this machine (http://localhost)");
  } else {
    button.disabled = true;  // until the server says it hears
    fetch("api/speech").then((r) => r.json()).then((speech) => {
      if (speech.available) {
        button.disabled = false;
      } else {
        unavailable(speech.reason);
      }
    }).catch(() => unavailable("the server could not be asked"))
      .finally(() => { document.body.dataset.speech = button.disabled ? "off" : "on"; });
  }
})();
