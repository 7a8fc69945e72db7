// Draws the server's tree JSON ({main, trees: [{id, root}]}, root = {name, kind,
// attributes, children}) as SVG boxes and edges, one diagram per BehaviorTree.
// Tidy layout: every subtree gets the breadth its children need, a parent is
// centred over its children, one row per depth. Top-down while it fits the
// panel, else left-to-right (a 30-step sequence stays readable as a column).
"use strict";

(function () {
  const SVG = "http://www.w3.org/2000/svg";
  const GAP_BREADTH = 14;   // between siblings
  const GAP_DEPTH = 34;     // between a parent and its children
  const PAD = 8;
  const FAMILY = 'system-ui, "DejaVu Sans", "Liberation Sans", "Segoe UI", Arial, sans-serif';  // as style.css
  const measureContext = document.createElement("canvas").getContext("2d");

  function textWidth(text, font) {
    measureContext.font = font;
    return measureContext.measureText(text).width;
  }

  function label(node) {
    if (node.kind === "control" && node.name === "Sequence") return "\u2192 Sequence";
    if (node.kind === "control" && node.name === "Fallback") return "? Fallback";
    return node.name;
  }

  // Sizes every node: the name, a small kind line, then one line per port value.
  function measure(node) {
    const lines = node.attributes.filter(([key]) => !key.startsWith("_")).map(([key, value]) => key + " = " + value);
    let width = Math.max(textWidth(label(node), "700 13px " + FAMILY), textWidth(node.kind, "10px " + FAMILY));
    for (const line of lines) width = Math.max(width, textWidth(line, "12px " + FAMILY));
    const box = {
      node, lines, children: node.children.map(measure),
      w: Math.ceil(Math.min(width, 320)) + 2 * PAD + (node.kind === "decorator" ? 16 : 0),
      h: 34 + 15 * lines.length,
    };
    return box;
  }

  // Lays out along `breadth` (x for top-down) and `depth` (y), per-depth rows.
  function layout(root, topDown) {
    const breadthOf = (b) => (topDown ? b.w : b.h);
    const depthOf = (b) => (topDown ? b.h : b.w);
    const rowSize = [];
    (function rows(b, d) {
      rowSize[d] = Math.max(rowSize[d] || 0, depthOf(b));
      b.children.forEach((c) => rows(c, d + 1));
    })(root, 0);
    const rowStart = [0];
    for (let d = 1; d < rowSize.length; d++) rowStart[d] = rowStart[d - 1] + rowSize[d - 1] + GAP_DEPTH;

    function span(b) {
      b.childSpan = b.children.reduce((sum, c) => sum + span(c), 0) + GAP_BREADTH * Math.max(0, b.children.length - 1);
      b.span = Math.max(breadthOf(b), b.childSpan);
      return b.span;
    }
    span(root);
    (function place(b, start, d) {
      let at = start + (b.span - b.childSpan) / 2;
      for (const c of b.children) {
        place(c, at, d + 1);
        at += c.span + GAP_BREADTH;
      }
      const centre = b.children.length
        ? (b.children[0].centre + b.children[b.children.length - 1].centre) / 2
        : start + b.span / 2;
      b.centre = centre;
      const along = centre - breadthOf(b) / 2;
      const across = rowStart[d];
      if (topDown) { b.x = along; b.y = across; } else { b.x = across; b.y = along; }
    })(root, 0, 0);
    const total = rowStart[rowStart.length - 1] + rowSize[rowSize.length - 1];
    return topDown ? { width: root.span, height: total } : { width: total, height: root.span };
  }

  function el(name, attributes, parent) {
    const e = document.createElementNS(SVG, name);
    for (const [k, v] of Object.entries(attributes || {})) e.setAttribute(k, v);
    if (parent) parent.appendChild(e);
    return e;
  }

  function text(parent, x, y, content, cls) {
    const t = el("text", { x, y, class: cls }, parent);
    t.textContent = content;  // text, never markup: a value may hold "<script>"
    return t;
  }

  function drawNode(svg, b, treeIds) {
    const n = b.node;
    let group = el("g", { class: "node " + n.kind, "data-name": n.name, "data-kind": n.kind }, svg);
    if (n.kind === "subtree" && treeIds.has(n.name)) {
      // A call: the box links to the called tree's diagram (Tab reaches it, Enter follows it).
      group = el("a", { href: "#tree-" + n.name, "aria-label": "go to the tree " + n.name }, group);
    }
    const title = el("title", {}, group);
    title.textContent = n.kind + " " + n.name + (b.lines.length ? "\n" + b.lines.join("\n") : "");
    if (n.kind === "decorator") {
      const x = b.x, y = b.y, w = b.w, h = b.h, s = 10;
      el("polygon", { points: `${x + s},${y} ${x + w - s},${y} ${x + w},${y + h / 2} ${x + w - s},${y + h} ${x + s},${y + h} ${x},${y + h / 2}` }, group);
    } else {
      el("rect", { x: b.x, y: b.y, width: b.w, height: b.h, rx: n.kind === "action" ? 9 : 4 }, group);
    }
    const left = b.x + PAD + (n.kind === "decorator" ? 8 : 0);
    text(group, left, b.y + 13, n.kind, "kind");
    text(group, left, b.y + 28, label(n), "name");
    b.lines.forEach((line, k) => text(group, left, b.y + 44 + 15 * k, line, "port"));
  }

  function drawEdges(svg, b, topDown) {
    for (const c of b.children) {
      let d;
      if (topDown) {
        const x1 = b.x + b.w / 2, y1 = b.y + b.h, x2 = c.x + c.w / 2, y2 = c.y, m = (y1 + y2) / 2;
        d = `M${x1},${y1} C${x1},${m} ${x2},${m} ${x2},${y2}`;
      } else {
        const x1 = b.x + b.w, y1 = b.y + b.h / 2, x2 = c.x, y2 = c.y + c.h / 2, m = (x1 + x2) / 2;
        d = `M${x1},${y1} C${m},${y1} ${m},${y2} ${x2},${y2}`;
      }
      el("path", { d, class: "edge" }, svg);
      drawEdges(svg, c, topDown);
    }
  }

  function count(b) { return 1 + b.children.reduce((s, c) => s + count(c), 0); }

  function drawOne(container, tree, treeIds, available) {
    const heading = document.createElement("h4");
    heading.id = "tree-" + tree.id;
    heading.tabIndex = -1;
    const root = tree.root ? measure(tree.root) : null;
    heading.textContent = tree.id + (root ? " \u2014 " + count(root) + " node" + (count(root) === 1 ? "" : "s") : "");
    container.appendChild(heading);
    if (!root) return;
    let topDown = true;
    let size = layout(root, true);
    if (size.width > available) {  // too wide for the panel: lay it out left-to-right
      topDown = false;
      size = layout(root, false);
    }
    const svg = el("svg", {
      width: size.width + 2, height: size.height + 2, viewBox: `-1 -1 ${size.width + 2} ${size.height + 2}`,
      role: "img", class: topDown ? "top-down" : "left-right", "data-tree": tree.id,
      "aria-label": "behavior tree " + tree.id + ", " + count(root) + " nodes",
    }, null);
    container.appendChild(svg);
    drawEdges(svg, root, topDown);
    (function all(b) { drawNode(svg, b, treeIds); b.children.forEach(all); })(root);
  }

  // Replaces the container's content with one diagram per tree, the main tree first.
  function draw(container, treeJson) {
    container.replaceChildren();
    if (!treeJson || !treeJson.trees || treeJson.trees.length === 0) {
      const p = document.createElement("p");
      p.className = "empty";
      p.textContent = "No tree yet: type a command on the left.";
      container.appendChild(p);
      return;
    }
    const trees = [...treeJson.trees].sort((a, b) => (a.id === treeJson.main ? -1 : b.id === treeJson.main ? 1 : 0));
    const ids = new Set(trees.map((t) => t.id));
    const available = Math.max(300, container.clientWidth - 16);
    for (const tree of trees) drawOne(container, tree, ids, available);
  }

  window.nlbtcTree = { draw };
})();
