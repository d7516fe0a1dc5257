#!/usr/bin/env node
// Runs the script of an animation.html written by scripts/plot.py against a
// minimal fake DOM (no browser needed) and prints the SVG of one frame.
//
//   node tests/plots/render_frame.js animation.html [FRACTION] [OUT.svg]
//
// FRACTION in [0, 1] picks the time t0 + FRACTION (t1 - t0) (default 0.5).
// Exit status 0 when the script ran and drew a frame with some elements;
// prints "elements N" on stderr. The printed SVG carries the namespace
// declaration that the inline <svg> of the HTML file does not need.
'use strict';
const fs = require('fs');

const [file, fracArg, out] = process.argv.slice(2);
if (!file) {
  console.error('usage: render_frame.js animation.html [FRACTION] [OUT.svg]');
  process.exit(2);
}
const html = fs.readFileSync(file, 'utf8');
const frac = fracArg === undefined ? 0.5 : parseFloat(fracArg);

class El {
  constructor(tag) {
    this.tagName = tag; this.attrs = {}; this.children = []; this.text = '';
    this.listeners = {}; this.style = {}; this.value = ''; this.checked = false; this.selected = false;
    this.namespaceURI = 'svg-namespace-from-the-document';
  }
  setAttribute(k, v) { this.attrs[k] = String(v); }
  getAttribute(k) { return this.attrs[k]; }
  appendChild(c) { this.children.push(c); if (this.tagName === 'select' && (c.selected || this.children.length === 1)) this.value = c.value; return c; }
  removeChild(c) { const i = this.children.indexOf(c); if (i >= 0) this.children.splice(i, 1); return c; }
  get firstChild() { return this.children[0] || null; }
  set textContent(v) { this.text = String(v); this.children = []; }
  get textContent() { return this.text; }
  addEventListener(ev, fn) { (this.listeners[ev] = this.listeners[ev] || []).push(fn); }
  count() { return 1 + this.children.reduce((n, c) => n + c.count(), 0); }
  serialize() {
    const esc = (s) => s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/"/g, '&quot;');
    const a = Object.entries(this.attrs).map(([k, v]) => ` ${k}="${esc(v)}"`).join('');
    const inner = esc(this.text) + this.children.map((c) => c.serialize()).join('');
    return `<${this.tagName}${a}>${inner}</${this.tagName}>`;
  }
}

const byId = {};
// Elements with an id in the HTML: attributes of the tag, text of <script>s.
for (const m of html.matchAll(/<([a-zA-Z]+)\b([^>]*)\bid="([^"]+)"([^>]*)>/g)) {
  const el = new El(m[1].toLowerCase());
  for (const a of (m[2] + ' ' + m[4]).matchAll(/([a-zA-Z-:]+)="([^"]*)"/g)) el.setAttribute(a[1], a[2]);
  if (/\bchecked\b/.test(m[2] + m[4])) el.checked = true;
  byId[m[3]] = el;
}
const scripts = [];
for (const m of html.matchAll(/<script([^>]*)>([\s\S]*?)<\/script>/g)) {
  const id = /id="([^"]+)"/.exec(m[1]);
  if (id && byId[id[1]]) byId[id[1]].text = m[2];
  if (!/type=/.test(m[1])) scripts.push(m[2]);
}
if (!byId.scene) { console.error('no <svg id="scene">'); process.exit(1); }

const document = {
  getElementById: (id) => byId[id] || null,
  createElementNS: (ns, tag) => {
    if (ns !== byId.scene.namespaceURI) throw new Error('createElementNS with an unexpected namespace ' + ns);
    return new El(tag);
  },
  createElement: (tag) => new El(tag),
  addEventListener: () => {},
};
const window = { requestAnimationFrame: () => 0, addEventListener: () => {} };
for (const code of scripts) new Function('document', 'window', code)(document, window);

const anim = window.nmpcAnimation;
if (!anim || typeof anim.render !== 'function') { console.error('the script did not define window.nmpcAnimation'); process.exit(1); }
const svg = anim.render(anim.t0 + frac * (anim.t1 - anim.t0));
const n = svg.count();
const doc = svg.serialize().replace('<svg ', '<svg xmlns="' + 'http' + '://www.w3.org/2000/svg" ');
if (out) fs.writeFileSync(out, doc); else process.stdout.write(doc + '\n');
console.error(`elements ${n} clock "${byId.clock ? byId.clock.text : ''}"`);
if (n < 10) { console.error('too few elements drawn'); process.exit(1); }
const bad = /NaN|undefined|Infinity/.exec(doc);
if (bad) { console.error('the frame contains ' + bad[0]); process.exit(1); }
