// The map viewer: draws the JSON in #map-data; nothing is fetched.
(function () {
  "use strict";
  const D = JSON.parse(document.getElementById("map-data").textContent);
  const NS = "http://www.w3.org/2000/svg";
  const COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
  const byId = new Map(D.places.map(p => [p.id, p]));

  function el(tag, attrs, parent, ns) {
    const e = ns ? document.createElementNS(NS, tag) : document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "text") e.textContent = v; else e.setAttribute(k, v);
    }
    if (parent) parent.appendChild(e);
    return e;
  }
  const svgEl = (tag, attrs, parent) => el(tag, attrs, parent, true);
  const colour = k => (k === null || k === undefined) ? "#444" : COLOURS[k % COLOURS.length];
  const pathName = path => "path (P" + path.id[0] + ", dstate " + path.id[1] + ")";

  function bounds() {
    const xs = D.places.map(p => p.x), ys = D.places.map(p => p.y);
    const u = D.underlay;
    if (u && u.extent) { xs.push(u.extent[0], u.extent[1]); ys.push(u.extent[2], u.extent[3]); }
    if (u) for (const [x, y] of u.path) { xs.push(x); ys.push(y); }
    const span = Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys), 1);
    const pad = 0.08 * span;
    const x0 = Math.min(...xs) - pad, x1 = Math.max(...xs) + pad;
    const y0 = Math.min(...ys) - pad, y1 = Math.max(...ys) + pad;
    return [x0, x1, y0, y1];
  }

  // World (metres, y up) to drawing units (y down, about 1000 across): SVG
  // text of a few hundredths of a unit would be clamped by the browser.
  let K = 1, X0 = 0, Y1 = 0;
  const sx = x => (x - X0) * K, sy = y => (Y1 - y) * K;

  function drawUnderlay(svg, u) {
    if (!u) return;
    if (u.image && u.extent) {
      const [x0, x1, y0, y1] = u.extent;
      svgEl("image", {href: u.image, x: sx(x0), y: sy(y1), width: (x1 - x0) * K, height: (y1 - y0) * K,
                      preserveAspectRatio: "none", opacity: 0.55}, svg);
    }
    for (const w of u.walls) svgEl("line", {class: "wall", x1: sx(w[0]), y1: sy(w[1]), x2: sx(w[2]), y2: sy(w[3])}, svg);
    if (u.path.length) {
      svgEl("polyline", {class: "robot", points: u.path.map(([x, y]) => sx(x) + "," + sy(y)).join(" ")}, svg);
    }
  }

  function drawMap(parent) {
    const [x0, x1, y0, y1] = bounds();
    K = 1000 / Math.max(x1 - x0, y1 - y0); X0 = x0; Y1 = y1;
    const svg = svgEl("svg", {class: "map", viewBox: [0, 0, (x1 - x0) * K, (y1 - y0) * K].join(" "),
                              preserveAspectRatio: "xMidYMid meet", id: "map-svg"}, parent);
    drawUnderlay(svg, D.underlay);
    for (const s of D.segments) {
      const a = byId.get(s.from), b = byId.get(s.to);
      const line = svgEl("line", {class: "segment", x1: sx(a.x), y1: sy(a.y), x2: sx(b.x), y2: sy(b.y),
                                  stroke: colour(s.path)}, svg);
      svgEl("title", {text: a.name + " dstate " + s.dstate + " - " + b.name + " dstate " + s.to_dstate}, line);
    }
    const r = 9, font = 22;
    for (const p of D.places) {
      const g = svgEl("g", {class: "place", "data-place": p.id, id: "place-" + p.id}, svg);
      svgEl("circle", {cx: sx(p.x), cy: sy(p.y), r: r}, g);
      const label = p.name + (p.visits.length > 1 ? " (" + p.visits.length + ")" : "");
      svgEl("text", {x: sx(p.x) + r * 1.2, y: sy(p.y) - r * 1.2, "font-size": font, text: label}, g);
      g.addEventListener("click", () => showPlace(p.id));
    }
    return svg;
  }

  function drawLegend(parent) {
    const box = el("div", {class: "legend"}, parent);
    el("div", {text: "Places: P<n> is the place first visited at visit n; (k) = visited k times. " +
                     "Click a place for its local perceptual model, star and visits."}, box);
    D.paths.forEach((path, k) => {
      const row = el("div", {}, box);
      el("span", {class: "swatch", style: "background:" + colour(k)}, row);
      row.appendChild(document.createTextNode(pathName(path) + ": " +
        path.places.map(q => byId.get(q) ? byId.get(q).name : q).join(" - ")));
    });
    if (D.underlay && D.underlay.label) el("div", {text: "Under the map: " + D.underlay.label}, box);
  }

  function showPlace(id) {
    const p = byId.get(id);
    const panel = document.getElementById("panel");
    panel.textContent = "";
    for (const g of document.querySelectorAll("svg.map .place")) {
      g.classList.toggle("selected", Number(g.dataset.place) === id);
    }
    el("h2", {text: "place " + p.name}, panel);
    el("p", {text: "visits: " + p.visits.join(", ")}, panel);
    const table = el("table", {class: "star"}, panel);
    const head = el("tr", {}, table);
    el("th", {text: "dstate"}, head); el("th", {text: "control law"}, head);
    p.star.forEach((law, i) => {
      const row = el("tr", {}, table);
      el("td", {text: String(i)}, row); el("td", {text: law}, row);
    });
    el("p", {class: "hint", text: "star: dstates clockwise from the first visit's arrival"}, panel);
    if (p.lpm) el("img", {src: p.lpm, alt: "local perceptual model of " + p.name, id: "lpm-image"}, panel);
    else el("p", {class: "hint", text: "no LPM picture for this place"}, panel);
  }

  function drawCounts(parent) {
    const n = D.counts.length;
    if (!n) { el("p", {class: "hint", text: "no candidate counts recorded"}, parent); return; }
    const W = 400, H = 200, L = 46, B = 28, T = 8, R = 10;
    const svg = svgEl("svg", {class: "counts", viewBox: "0 0 " + W + " " + H, id: "counts-svg"}, parent);
    const vals = D.counts.map(v => (v === null ? null : Math.max(1, v)));
    const top = Math.max(1, Math.ceil(Math.log10(Math.max(1, ...vals.filter(v => v !== null))) + 1e-9));
    const X = i => L + (n === 1 ? 0 : (i * (W - L - R)) / (n - 1));
    const Y = v => H - B - (Math.log10(v) / Math.max(1, top)) * (H - B - T);
    for (let e = 0; e <= Math.max(1, top); e++) {
      svgEl("line", {x1: L, x2: W - R, y1: Y(10 ** e), y2: Y(10 ** e), stroke: "#ddd"}, svg);
      svgEl("text", {x: L - 4, y: Y(10 ** e) + 4, "text-anchor": "end", text: String(10 ** e)}, svg);
    }
    const step = Math.max(1, Math.ceil(n / 10));
    for (let i = 0; i < n; i += step) {
      svgEl("text", {x: X(i), y: H - B + 14, "text-anchor": "middle", text: String(i + 1)}, svg);
    }
    svgEl("text", {x: (L + W) / 2, y: H - 2, "text-anchor": "middle", text: "travel"}, svg);
    const pts = vals.map((v, i) => v === null ? null : X(i) + "," + Y(v)).filter(s => s !== null);
    svgEl("polyline", {points: pts.join(" "), fill: "none", stroke: "#1f77b4", "stroke-width": 1.5}, svg);
    vals.forEach((v, i) => {
      if (v === null) return;
      const c = svgEl("circle", {cx: X(i), cy: Y(v), r: 2.5, fill: D.capped[i] ? "#d62728" : "#1f77b4"}, svg);
      svgEl("title", {text: "after travel " + (i + 1) + ": " + D.counts[i] + (D.capped[i] ? "+ (cap)" : "")}, c);
    });
    el("p", {class: "hint", text: "candidate maps after each travel (log scale; red: counting stopped at the cap)"}, parent);
  }

  function drawMisperceived(parent) {
    const list = el("ul", {id: "misperceived"}, parent);
    if (!D.misperceived.length) {
      el("p", {class: "hint", text: "none: the preferred map explains every observation as made"}, parent);
    }
    for (const m of D.misperceived) el("li", {text: JSON.stringify(m)}, list);
  }

  function drawTruth(parent) {
    const t = D.truth;
    const box = el("section", {id: "truth"}, parent);
    el("h2", {text: "truth"}, box);
    if (!t) { el("p", {class: "hint", text: "no ground truth for this run"}, box); return; }
    const table = el("table", {}, box);
    const head = el("tr", {}, table);
    ["", "places", "paths", "segments"].forEach(h => el("th", {text: h}, head));
    const ours = el("tr", {}, table);
    el("td", {text: "preferred map"}, ours);
    for (const k of ["num_places", "num_paths", "num_segments"]) el("td", {text: String(D.sizes[k])}, ours);
    const truth = el("tr", {}, table);
    el("td", {text: "truth"}, truth);
    for (const k of ["num_places", "num_paths", "num_segments"]) el("td", {text: String(t[k])}, truth);
    el("p", {text: t.correct ? "the preferred map is the true map (visits grouped as the true places)"
                             : "the preferred map is not the true map"}, box);
    if (D.truth_image) el("img", {src: D.truth_image, alt: "the world with its true places"}, box);
    if (D.truth_label) el("p", {class: "hint", text: D.truth_label}, box);
  }

  function build() {
    const app = document.getElementById("app");
    const header = el("header", {}, app);
    el("h1", {text: D.title || "topological map"}, header);
    el("p", {text: D.summary}, header);
    const main = el("main", {}, app);
    const mapBox = el("section", {id: "map-section"}, main);
    el("h2", {text: "preferred map on its relaxed layout"}, mapBox);
    drawMap(mapBox);
    drawLegend(mapBox);
    const side = el("div", {id: "side"}, main);
    const panel = el("section", {id: "panel"}, side);
    el("p", {class: "hint", text: "click a place on the map"}, panel);
    const counts = el("section", {id: "counts"}, side);
    el("h2", {text: "candidate maps"}, counts);
    drawCounts(counts);
    const mis = el("section", {id: "misperceived-section"}, side);
    el("h2", {text: "misperceived observations"}, mis);
    drawMisperceived(mis);
    drawTruth(D.truth ? main : side);
    document.body.dataset.ready = "yes";
  }

  build();
})();
