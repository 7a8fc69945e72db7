// The page: compiles what is typed (debounced, or at once on Enter), shows the
// read-back, the tree, the XML and the LF, underlines the words a problem is
// about and offers its did-you-mean as a button. Everything the server sends
// is put in with textContent, never as markup.
"use strict";

(function () {
  const $ = (id) => document.getElementById(id);
  const box = $("commands"), backdrop = $("backdrop"), statusLine = $("status");
  const HISTORY_KEY = "nlbtc.history";
  const HISTORY_MAX = 30;
  const DEBOUNCE_MS = 300;
  const EXAMPLES = [
    ['find the red buoy then say "found it"', "text"],
    ["dive 2 m then go forward 6 feet then turn left 90 degrees", "text"],
    ['find the orange buoy, otherwise say "no orange buoy"', "text"],
    ["keep trying to grab object marker up to 3 times", "text"],
    ['say "starting"\nsearch: yaw 45 units then find the red buoy\nrun search twice\nsurface 1 m', "text"],
    ["go to the gaol then mvoe forward 2 m", "text"],
    ["( seq ( move ( x lambda ( $0 ( 2.5 ) ) ) ) ( say ( words lambda ( $1 ( \"done\" ) ) ) ) )", "lf"],
  ];

  let latest = 0;          // number of the newest request; older answers are dropped
  let timer = null;
  let lastResult = null;   // the newest answer shown
  let lastDiagnostics = [];

  function mode() { return document.querySelector('input[name="mode"]:checked').value; }
  function setMode(value) { document.querySelector(`input[name="mode"][value="${value}"]`).checked = true; }

  // ---- byte columns (the API's, as GCC counts) -> string indices ----------
  const encoder = new TextEncoder(), decoder = new TextDecoder();
  function lineStarts(text) {
    const starts = [0];
    for (let i = 0; i < text.length; i++) if (text[i] === "\n") starts.push(i + 1);
    return starts;
  }
  function lineText(text, starts, line) {
    const begin = starts[line - 1];
    if (begin === undefined) return null;
    const end = line < starts.length ? starts[line] - 1 : text.length;
    return text.slice(begin, end);
  }
  // Index into `text` of 1-based byte column `col` on 1-based `line`.
  function indexOf(text, starts, line, col) {
    const content = lineText(text, starts, line);
    if (content === null) return null;
    const bytes = encoder.encode(content);
    const prefix = decoder.decode(bytes.slice(0, Math.max(0, Math.min(col - 1, bytes.length))));
    return starts[line - 1] + prefix.length;
  }
  function spanOf(text, d) {
    if (!d.in_input || d.line < 1) return null;
    const starts = lineStarts(text);
    const begin = indexOf(text, starts, d.line, d.col);
    if (begin === null) return null;
    let end = d.end_line === d.line ? indexOf(text, starts, d.line, d.end_col) : indexOf(text, starts, d.end_line, d.end_col);
    if (end === null || end <= begin + 1) {
      // A caret at one column: underline the word it starts.
      const rest = text.slice(begin).match(/^[^\s]+/);
      end = begin + (rest ? rest[0].length : 1);
    }
    return [begin, Math.min(end, text.length)];
  }

  // ---- the underlines: the backdrop repeats the text with <mark>s ----------
  function renderBackdrop() {
    const text = box.value;
    const spans = [];
    for (const d of lastDiagnostics) {
      const s = spanOf(text, d);
      if (s) spans.push({ begin: s[0], end: s[1], severity: d.severity });
    }
    spans.sort((a, b) => a.begin - b.begin);
    backdrop.replaceChildren();
    let at = 0;
    for (const s of spans) {
      if (s.begin < at) continue;  // overlapping: keep the first
      backdrop.appendChild(document.createTextNode(text.slice(at, s.begin)));
      const mark = document.createElement("mark");
      mark.className = s.severity;
      mark.textContent = text.slice(s.begin, s.end);
      backdrop.appendChild(mark);
      at = s.end;
    }
    backdrop.appendChild(document.createTextNode(text.slice(at) + "\n"));
    backdrop.scrollTop = box.scrollTop;
  }

  // ---- problems, with their fixes as buttons -------------------------------
  function applyFix(fix) {
    const text = box.value, starts = lineStarts(text);
    const begin = indexOf(text, starts, fix.line, fix.col), end = indexOf(text, starts, fix.line, fix.end_col);
    if (begin === null || end === null) return;
    box.value = text.slice(0, begin) + fix.replacement + text.slice(end);
    box.focus();
    box.setSelectionRange(begin + fix.replacement.length, begin + fix.replacement.length);
    compileNow("fix");
  }

  function showDiagnostics(diagnostics, requestError) {
    const list = $("diagnostics");
    list.replaceChildren();
    if (requestError) {
      const li = document.createElement("li");
      li.className = "error";
      li.textContent = requestError;
      list.appendChild(li);
      return;
    }
    if (diagnostics.length === 0) {
      const li = document.createElement("li");
      li.className = "none";
      li.textContent = "none";
      list.appendChild(li);
      return;
    }
    const text = box.value;
    for (const d of diagnostics) {
      const li = document.createElement("li");
      li.className = d.severity;
      const where = document.createElement("span");
      where.className = "where";
      where.textContent = d.line > 0 ? (d.in_input ? `line ${d.line}, col ${d.col}` : "in the logical form read")
                                     : "the whole input";
      li.appendChild(where);
      const s = spanOf(text, d);
      if (s) {
        const words = document.createElement("span");
        words.className = "words";
        words.textContent = text.slice(s[0], s[1]);
        li.appendChild(words);
        li.appendChild(document.createTextNode(" "));
      }
      li.appendChild(document.createTextNode(d.severity + ": " + d.message));
      if (d.source_line) {
        const quote = document.createElement("span");
        quote.className = "quote";
        quote.textContent = d.source_line;
        li.appendChild(quote);
      }
      for (const fix of d.fixes || []) {
        const b = document.createElement("button");
        b.type = "button";
        b.className = "fix";
        b.textContent = "use \u201c" + fix.replacement + "\u201d (" + fix.label + ")";
        b.setAttribute("aria-label", "fix: " + fix.label);
        b.addEventListener("click", () => applyFix(fix));
        li.appendChild(b);
      }
      list.appendChild(li);
    }
  }

  // ---- results -------------------------------------------------------------
  function showResult(result) {
    lastResult = result;
    lastDiagnostics = result.diagnostics || [];
    const readback = $("readback");
    if (result.ok || result.forms > 0) {
      readback.textContent = result.text;
      readback.classList.remove("empty");
    } else {
      readback.textContent = "Nothing to read back yet: see the problems on the left.";
      readback.classList.add("empty");
    }
    window.nlbtcTree.draw($("tree"), result.tree);
    $("xml").textContent = result.xml || "";
    $("lf").textContent = result.lf || "";
    $("copy").disabled = $("download").disabled = !result.xml;
    showDiagnostics(lastDiagnostics);
    renderBackdrop();
    const errors = lastDiagnostics.filter((d) => d.severity === "error").length;
    statusLine.className = errors ? "bad" : "";
    statusLine.textContent = errors ? `${errors} problem${errors === 1 ? "" : "s"} to fix`
      : `compiled: ${result.forms} tree${result.forms === 1 ? "" : "s"}`;
    document.body.dataset.compiled = String(latest);  // for the browser test: this answer is on screen
  }

  function showRequestError(message) {
    lastDiagnostics = [];
    renderBackdrop();
    showDiagnostics([], message);
    statusLine.className = "bad";
    statusLine.textContent = message;
    document.body.dataset.compiled = String(latest);
  }

  async function compile(reason) {
    const text = box.value;
    const number = ++latest;
    if (text.trim() === "") {
      lastDiagnostics = [];
      renderBackdrop();
      showDiagnostics([]);
      $("readback").textContent = "";
      window.nlbtcTree.draw($("tree"), null);
      $("xml").textContent = $("lf").textContent = "";
      statusLine.textContent = "";
      document.body.dataset.compiled = String(number);
      return;
    }
    const request = { [mode()]: text, format: $("format").value };
    const beam = parseInt($("beam").value, 10);
    if (beam >= 1 && beam <= 64) request.beam = beam;
    statusLine.className = "";
    statusLine.textContent = "compiling\u2026";
    let answer, body;
    try {
      answer = await fetch("api/compile", {
        method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(request),
      });
      body = await answer.json();
    } catch (e) {
      if (number === latest) showRequestError("cannot reach the nlbtc server (" + e.message + "); is it still running?");
      return;
    }
    if (number !== latest) return;  // a newer request is on its way
    if (!answer.ok) {
      showRequestError(body && body.error ? body.error : "the server answered " + answer.status);
      return;
    }
    showResult(body);
    if (body.ok && reason !== "typing") remember(text, mode());
  }

  function compileNow(reason) {
    clearTimeout(timer);
    timer = null;
    compile(reason);
  }

  // ---- history (this browser's storage) -------------------------------------
  function history() {
    try { return JSON.parse(localStorage.getItem(HISTORY_KEY) || "[]"); } catch (e) { return []; }
  }
  function remember(text, m) {
    const items = history().filter((h) => !(h.text === text && h.mode === m));
    items.unshift({ text, mode: m });
    try { localStorage.setItem(HISTORY_KEY, JSON.stringify(items.slice(0, HISTORY_MAX))); } catch (e) { /* full */ }
    showHistory();
  }
  function showHistory() {
    const list = $("history");
    list.replaceChildren();
    const items = history();
    if (items.length === 0) {
      const li = document.createElement("li");
      li.className = "empty";
      li.textContent = "Commands that compile are kept here (in this browser only).";
      list.appendChild(li);
      return;
    }
    for (const h of items) {
      const li = document.createElement("li");
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = h.text;
      b.addEventListener("click", () => load(h.text, h.mode));
      li.appendChild(b);
      list.appendChild(li);
    }
  }

  function load(text, m) {
    setMode(m);
    box.value = text;
    box.focus();
    compileNow("load");
  }

  // ---- schema side panel -----------------------------------------------------
  async function showSchema() {
    let schema;
    try {
      schema = await (await fetch("api/schema")).json();
    } catch (e) {
      $("frame").textContent = "the schema could not be read from the server";
      return;
    }
    $("frame").textContent = `Body frame ${schema.frame}. Each action and what it takes:`;
    const holder = $("actions");
    holder.replaceChildren();
    for (const action of schema.actions) {
      const details = document.createElement("details");
      const summary = document.createElement("summary");
      summary.textContent = action.id;
      const lf = document.createElement("span");
      lf.className = "lf";
      lf.textContent = action.lf;
      summary.appendChild(lf);
      details.appendChild(summary);
      if (action.description) {
        const p = document.createElement("p");
        p.className = "desc";
        p.textContent = action.description;
        details.appendChild(p);
      }
      if (action.ports.length) {
        const table = document.createElement("table");
        const head = table.insertRow();
        for (const h of ["port", "type", "unit", "default", "what"]) {
          const th = document.createElement("th");
          th.textContent = h;
          head.appendChild(th);
        }
        for (const port of action.ports) {
          const row = table.insertRow();
          const code = document.createElement("code");
          code.textContent = port.name + (port.required ? " *" : "");
          row.insertCell().appendChild(code);
          row.insertCell().textContent = port.type;
          row.insertCell().textContent = port.unit || "";
          row.insertCell().textContent = port.default === null ? "" : port.default;
          row.insertCell().textContent = port.description;
        }
        details.appendChild(table);
      }
      holder.appendChild(details);
    }
  }

  // ---- copy and download -----------------------------------------------------
  async function copyXml() {
    const xml = lastResult ? lastResult.xml : "";
    const button = $("copy");
    try {
      await navigator.clipboard.writeText(xml);
    } catch (e) {
      // Not a secure context (served to another machine over http): select it for Ctrl+C.
      const range = document.createRange();
      range.selectNodeContents($("xml"));
      const selection = window.getSelection();
      selection.removeAllRanges();
      selection.addRange(range);
      document.execCommand && document.execCommand("copy");
    }
    button.textContent = "copied";
    button.classList.add("done");
    setTimeout(() => { button.textContent = "copy"; button.classList.remove("done"); }, 1500);
  }

  function downloadXml() {
    if (!lastResult || !lastResult.xml) return;
    const url = URL.createObjectURL(new Blob([lastResult.xml], { type: "application/xml" }));
    const a = document.createElement("a");
    a.href = url;
    a.download = "mission.xml";
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  }

  // ---- words heard by the microphone (speech.js) -----------------------------
  // Into the box for the user to check: over the selection if there is one, else as a line of their own at the
  // end. Not compiled until the user says so (Ctrl+Enter, Compile).
  function insertHeard(words) {
    const text = box.value;
    let begin = box.selectionStart, end = box.selectionEnd, insert = words;
    if (begin === end) {
      begin = end = text.length;
      if (text.length > 0 && !text.endsWith("\n")) insert = "\n" + words;
    }
    setMode("text");
    box.value = text.slice(0, begin) + insert + text.slice(end);
    clearTimeout(timer);
    lastDiagnostics = [];
    renderBackdrop();
    showDiagnostics([]);
    box.focus();
    box.setSelectionRange(begin + insert.length, begin + insert.length);
    statusLine.className = "";
    statusLine.textContent = "not compiled yet: check the words, then Ctrl+Enter or Compile";
  }
  window.nlbtcPage = { insertHeard };

  // ---- wiring ---------------------------------------------------------------
  box.addEventListener("input", () => {
    renderBackdrop();
    clearTimeout(timer);
    timer = setTimeout(() => compile("typing"), DEBOUNCE_MS);
  });
  box.addEventListener("scroll", () => { backdrop.scrollTop = box.scrollTop; });
  box.addEventListener("keydown", (e) => {
    if (e.key === "Enter" && (e.ctrlKey || e.metaKey)) {
      e.preventDefault();
      compileNow("enter");
    } else if (e.key === "Enter" && !e.shiftKey) {
      // The newline goes in as usual (a mission is several lines); compile right after it.
      setTimeout(() => compileNow("enter"), 0);
    }
  });
  new ResizeObserver(() => { backdrop.style.height = box.offsetHeight + "px"; }).observe(box);
  $("compile").addEventListener("click", () => compileNow("button"));
  $("format").addEventListener("change", () => compileNow("option"));
  $("beam").addEventListener("change", () => compileNow("option"));
  for (const radio of document.querySelectorAll('input[name="mode"]')) radio.addEventListener("change", () => compileNow("option"));
  $("copy").addEventListener("click", copyXml);
  $("download").addEventListener("click", downloadXml);
  $("clear-history").addEventListener("click", () => { localStorage.removeItem(HISTORY_KEY); showHistory(); });
  document.addEventListener("keydown", (e) => {
    if (!e.altKey || e.ctrlKey) return;
    const target = { 1: "commands", 2: "readback-title", 3: "tree-title", 4: "xml-title" }[e.key];
    if (target) {
      e.preventDefault();
      $(target).focus();
      $(target).scrollIntoView({ block: "nearest" });
    }
  });

  const examples = $("examples");
  for (const [text, m] of EXAMPLES) {
    const li = document.createElement("li");
    const b = document.createElement("button");
    b.type = "button";
    b.textContent = text;
    b.addEventListener("click", () => load(text, m));
    li.appendChild(b);
    examples.appendChild(li);
  }
  showHistory();
  showSchema();
  $("copy").disabled = $("download").disabled = true;
  window.nlbtcTree.draw($("tree"), null);
  renderBackdrop();
  box.focus();
  document.body.dataset.ready = "1";
})();
