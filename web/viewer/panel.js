// The viewer's DOM around the canvas: toolbar (fit, reset, clipping plane, PNG/GLB), the
// structure tree with visibility toggles and per-structure options and quantities, colour
// bars, the pick read-out and a message line for errors and warnings. Plain DOM, styled by
// one injected stylesheet scoped under .tgv-root, themed through CSS variables.
//
// The structure panel folds into the toolbar's "Structures" button: folded by default in a
// viewer narrower than NARROW_PX (a Studio pane), open in a wider one, until the user
// chooses. The viewer frames the scene in the area the toolbar and the open panel leave
// free (reservedInsets), so the panel never covers a fitted model.
import { COLORMAP_NAMES, colormapRGB, formatNumber } from './colormaps.js';

const STYLE_ID = 'tgv-viewer-style';
export const NARROW_PX = 600;
// An open panel is left out of the framed area only while that leaves this share of the
// width for the model; in a viewer too narrow for that it is a drop-down over the view.
const MIN_FREE_SHARE = 0.45;
const CSS = `
.tgv-root { position: relative; width: 100%; height: 100%; overflow: hidden; font: 12px/1.35 system-ui, sans-serif;
  color: var(--tgv-fg); background: var(--tgv-bg); user-select: none; }
.tgv-root.tgv-dark { --tgv-bg: #1e1f22; --tgv-fg: #dcdde0; --tgv-panel: rgba(38,40,44,0.92); --tgv-line: #3b3e44; --tgv-accent: #6aa3ff; --tgv-error: #ff7b72; }
.tgv-root.tgv-light { --tgv-bg: #f4f5f7; --tgv-fg: #1f2328; --tgv-panel: rgba(255,255,255,0.93); --tgv-line: #d0d4da; --tgv-accent: #0a62d0; --tgv-error: #c9251d; }
.tgv-canvas { position: absolute; inset: 0; width: 100%; height: 100%; display: block; touch-action: none; }
.tgv-toolbar { position: absolute; top: 6px; left: 6px; right: 6px; display: flex; flex-wrap: wrap; gap: 6px; align-items: center;
  pointer-events: none; }
.tgv-toolbar > * { pointer-events: auto; }
.tgv-toolbar button, .tgv-toolbar select { background: var(--tgv-panel); color: var(--tgv-fg); border: 1px solid var(--tgv-line);
  border-radius: 4px; padding: 2px 8px; font: inherit; cursor: pointer; }
.tgv-group { display: flex; gap: 4px; align-items: center; background: var(--tgv-panel); border: 1px solid var(--tgv-line);
  border-radius: 4px; padding: 2px 6px; }
.tgv-group button, .tgv-group select { border: none; padding: 1px 4px; background: transparent; }
.tgv-title { margin-left: auto; opacity: 0.8; background: var(--tgv-panel); padding: 2px 8px; border-radius: 4px; }
.tgv-panel { position: absolute; top: 40px; left: 6px; width: 250px; max-height: calc(100% - 50px); overflow: auto;
  background: var(--tgv-panel); border: 1px solid var(--tgv-line); border-radius: 6px; padding: 6px; box-sizing: border-box; }
.tgv-panel:empty, .tgv-root.tgv-collapsed .tgv-panel { display: none; }
.tgv-toolbar .tgv-panel-toggle[aria-expanded=true] { border-color: var(--tgv-accent); }
.tgv-panel-toggle .tgv-badge { margin-left: 4px; opacity: 0.7; }
.tgv-panel-toggle.tgv-has-warning .tgv-badge::after { content: ' ⚠'; color: var(--tgv-error); }
.tgv-root.tgv-empty .tgv-toolbar, .tgv-root.tgv-empty .tgv-panel:not(:has(.tgv-message)) { display: none; }
.tgv-message { white-space: pre-wrap; margin-bottom: 4px; }
.tgv-message.tgv-error { color: var(--tgv-error); font-weight: 600; }
.tgv-message.tgv-warning { opacity: 0.8; }
.tgv-structure { border-top: 1px solid var(--tgv-line); padding: 4px 0; }
.tgv-structure:first-child { border-top: none; }
.tgv-head { display: flex; gap: 6px; align-items: center; }
.tgv-name { font-weight: 600; flex: 1; overflow: hidden; text-overflow: ellipsis; white-space: nowrap; }
.tgv-kind { opacity: 0.6; font-size: 11px; }
.tgv-structure details { margin: 2px 0 0 20px; }
.tgv-structure summary { cursor: pointer; opacity: 0.75; }
.tgv-row { display: flex; gap: 6px; align-items: center; margin: 3px 0; }
.tgv-row > label:first-child { width: 78px; opacity: 0.8; }
.tgv-row input[type=number] { width: 72px; }
.tgv-row input, .tgv-row select { font: inherit; background: transparent; color: inherit; border: 1px solid var(--tgv-line); border-radius: 3px; }
.tgv-row input[type=color] { padding: 0; width: 34px; height: 18px; }
.tgv-colorbars { position: absolute; right: 8px; bottom: 8px; display: flex; flex-direction: column; gap: 6px; align-items: flex-end; pointer-events: none; }
.tgv-colorbar { background: var(--tgv-panel); border: 1px solid var(--tgv-line); border-radius: 4px; padding: 4px 6px; }
.tgv-colorbar canvas { display: block; width: 180px; height: 10px; border-radius: 2px; }
.tgv-ticks { position: relative; height: 14px; width: 180px; font-size: 10px; }
.tgv-ticks span { position: absolute; transform: translateX(-50%); white-space: nowrap; }
.tgv-pickinfo { position: absolute; left: 264px; bottom: 8px; max-width: 360px; max-height: 45%; overflow: auto;
  background: var(--tgv-panel); border: 1px solid var(--tgv-line); border-radius: 6px; padding: 6px 8px; }
.tgv-root.tgv-collapsed .tgv-pickinfo { left: 6px; }
.tgv-pickinfo[hidden] { display: none; }
.tgv-pickinfo table { border-collapse: collapse; }
.tgv-pickinfo td { padding: 1px 6px 1px 0; vertical-align: top; }
.tgv-pickinfo td:first-child { opacity: 0.7; }
`;

function el(tag, attrs = {}, children = []) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of [].concat(children)) if (c) e.append(c);
  return e;
}

const toHex = (rgb) => `#${rgb.map((c) => Math.round(Math.min(1, Math.max(0, c)) * 255).toString(16).padStart(2, '0')).join('')}`;
const fromHex = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16) / 255);
// Picked positions and values print exactly (shortest round-trip form): the file keeps the
// program's f64 numbers so that the viewer can show them, not a rounded neighbour.
const exact = (x) => (Number.isNaN(x) ? 'NaN (no data)' : String(x));
const formatVector = (v) => `(${v.map(exact).join(', ')})`;

export class ViewerPanel {
  // actions: callbacks into the viewer {fit, reset, clip(axis, fraction, flip), screenshot,
  // exportGLB, changed(structure), layout()}: changed() follows any edit the user makes to a
  // structure, layout() a fold or unfold of the panel (the framed area changes).
  constructor(container, actions) {
    this.actions = actions;
    if (!document.getElementById(STYLE_ID)) {
      document.head.append(el('style', { id: STYLE_ID, text: CSS }));
    }
    this.root = el('div', { class: 'tgv-root' });
    this.canvasHost = this.root;
    this.axis = el('select', { class: 'tgv-clip-axis', title: 'clipping plane axis', onchange: () => this.clipChanged() },
      ['off', 'x', 'y', 'z'].map((a) => el('option', { value: a, text: a === 'off' ? 'clip off' : `clip ${a}` })));
    this.offset = el('input', { type: 'range', class: 'tgv-clip-offset', min: 0, max: 1000, value: 500, title: 'clipping plane position', oninput: () => this.clipChanged() });
    this.flip = el('input', { type: 'checkbox', class: 'tgv-clip-flip', title: 'keep the other side', onchange: () => this.clipChanged() });
    this.title = el('span', { class: 'tgv-title' });
    this.badge = el('span', { class: 'tgv-badge' });
    this.toggle = el('button', {
      class: 'tgv-panel-toggle', title: 'show or hide the structures and their options', 'aria-expanded': 'true',
      onclick: () => this.setPanelOpen(!this.panelOpen, true),
    }, ['☰ Structures', this.badge]);
    this.panelOpen = true;
    this.panelChosen = false;   // the user folded or unfolded it: width no longer decides
    this.toolbar = el('div', { class: 'tgv-toolbar' }, [
      this.toggle,
      el('div', { class: 'tgv-group' }, [
        el('button', { class: 'tgv-fit', text: 'Fit', title: 'frame the whole scene', onclick: () => actions.fit() }),
        el('button', { class: 'tgv-reset', text: 'Reset', title: "the scene's camera (or the framed view)", onclick: () => actions.reset() }),
      ]),
      el('div', { class: 'tgv-group' }, [this.axis, this.offset, el('label', { title: 'keep the other side' }, [this.flip, 'flip'])]),
      el('div', { class: 'tgv-group' }, [
        el('button', { class: 'tgv-png', text: 'PNG', title: 'save a screenshot', onclick: () => actions.screenshot() }),
        el('button', { class: 'tgv-glb', text: 'GLB', title: 'export the scene as glTF binary', onclick: () => actions.exportGLB() }),
      ]),
      this.title,
    ]);
    this.message = el('div', { class: 'tgv-message' });
    this.tree = el('div', { class: 'tgv-tree' });
    this.panel = el('div', { class: 'tgv-panel' }, [this.message, this.tree]);
    this.colorbars = el('div', { class: 'tgv-colorbars' });
    this.pickInfo = el('div', { class: 'tgv-pickinfo', hidden: true });
    this.root.append(this.toolbar, this.panel, this.colorbars, this.pickInfo);
    container.append(this.root);
  }

  // Folds (false) or unfolds the structure panel; byUser: the user's choice, kept from then on.
  setPanelOpen(open, byUser = false) {
    if (byUser) this.panelChosen = true;
    if (open === this.panelOpen) return;
    this.panelOpen = open;
    this.root.classList.toggle('tgv-collapsed', !open);
    this.toggle.setAttribute('aria-expanded', String(open));
    this.actions.layout?.();
  }

  // The viewer's size changed: a narrow viewer folds the panel, a wide one unfolds it,
  // unless the user has chosen.
  layout(width) {
    if (!this.panelChosen) this.setPanelOpen(width >= NARROW_PX);
    // below the toolbar, however many rows it wraps to
    const bar = this.toolbar.offsetHeight;
    if (bar) this.panel.style.top = `${6 + bar + 6}px`;
    this.panel.style.maxHeight = `calc(100% - ${bar + 24}px)`;
  }

  // CSS pixels at the top (toolbar) and the left (the open panel) of the view that the
  // framed scene keeps clear of.
  reservedInsets() {
    const root = this.root.getBoundingClientRect();
    const bar = this.toolbar.getBoundingClientRect();
    const top = this.toolbar.offsetParent && bar.height ? Math.max(0, bar.bottom - root.top) + 4 : 0;
    let left = 0;
    if (this.panelOpen && this.tree.childElementCount && this.panel.offsetParent) {
      const p = this.panel.getBoundingClientRect();
      const right = p.right - root.left + 4;
      if (p.width && root.width - right >= MIN_FREE_SHARE * root.width) left = right;
    }
    return { top, left };
  }

  setTheme(theme) {
    this.root.classList.toggle('tgv-light', theme === 'light');
    this.root.classList.toggle('tgv-dark', theme !== 'light');
  }

  setTitle(text) {
    this.title.textContent = text || '';
    this.title.hidden = !text;
  }

  // kind: 'error' | 'warning' | '' (clears when text is empty).
  showMessage(text, kind = '') {
    // an error is not left in a folded panel; a warning marks the Structures button
    if (text && kind === 'error') this.setPanelOpen(true);
    this.toggle.classList.toggle('tgv-has-warning', !!text && kind === 'warning');
    this.message.textContent = text || '';
    this.message.className = `tgv-message${kind ? ` tgv-${kind}` : ''}`;
    this.message.hidden = !text;
    if (!text) this.message.remove(); else if (!this.message.parentNode) this.panel.prepend(this.message);
  }

  clipChanged() {
    this.actions.clip(this.axis.value, Number(this.offset.value) / 1000, this.flip.checked);
  }

  // ---------------------------------------------------------------- structure tree
  showStructures(structures) {
    this.tree.replaceChildren(...structures.map((s) => this.structureNode(s)));
    this.badge.textContent = structures.length ? String(structures.length) : '';
  }

  structureNode(s) {
    const visible = el('input', {
      type: 'checkbox', class: 'tgv-visible', title: 'show / hide', checked: s.visible,
      onchange: (e) => { s.setVisible(e.target.checked); this.actions.changed(s); },
    });
    const body = el('details', {}, [
      el('summary', { text: 'options' }),
      ...s.optionControls().map((c) => this.optionRow(s, c)),
      ...this.quantityRows(s),
    ]);
    return el('div', { class: 'tgv-structure', 'data-name': s.name, 'data-kind': s.kind }, [
      el('div', { class: 'tgv-head' }, [visible, el('span', { class: 'tgv-name', text: s.name, title: s.name }), el('span', { class: 'tgv-kind', text: s.kind })]),
      body,
    ]);
  }

  optionRow(s, c) {
    let input;
    const set = (value) => { s.setOption(c.key, value); this.actions.changed(s); };
    if (c.type === 'color') {
      input = el('input', { type: 'color', value: toHex(s.options[c.key]), oninput: (e) => set(fromHex(e.target.value)) });
    } else if (c.type === 'select') {
      input = el('select', { onchange: (e) => set(e.target.value) },
        c.choices.map((v) => el('option', { value: v, text: v, selected: s.options[c.key] === v })));
    } else if (c.type === 'checkbox') {
      input = el('input', { type: 'checkbox', checked: s.options[c.key], onchange: (e) => set(e.target.checked) });
    } else {
      input = el('input', {
        type: 'number', min: c.min, step: Number(c.step.toPrecision(2)), value: Number(s.options[c.key].toPrecision(4)),
        onchange: (e) => { const v = Number(e.target.value); if (v > 0) set(v); },
      });
    }
    input.classList.add(`tgv-opt-${c.key}`);
    return el('div', { class: 'tgv-row' }, [el('label', { text: c.label }), input]);
  }

  quantityRows(s) {
    const rows = [];
    const colorQs = s.colorQuantities();
    if (colorQs.length && s.kind !== 'heatmap') {
      rows.push(el('div', { class: 'tgv-row' }, [
        el('label', { text: 'colour by' }),
        el('select', {
          class: 'tgv-color-by',
          onchange: (e) => { s.setColorQuantity(e.target.value === '' ? null : e.target.value); this.refreshScalarRows(s, container); this.actions.changed(s); },
        }, [el('option', { value: '', text: '(base colour)', selected: !s.colorQuantity }),
          ...colorQs.map((q) => el('option', { value: q.name, text: `${q.name} (${q.constructor.kind}, ${q.on})`, selected: s.colorQuantity === q }))]),
      ]));
    }
    const container = el('div', { class: 'tgv-scalar-controls' });
    this.refreshScalarRows(s, container);
    rows.push(container);
    for (const v of s.vectorQuantities()) {
      rows.push(el('div', { class: 'tgv-row' }, [
        el('label', { text: 'vectors' }),
        el('label', {}, [el('input', {
          type: 'checkbox', class: 'tgv-vector', checked: v.visible,
          onchange: (e) => { v.setVisible(e.target.checked); this.actions.changed(s); },
        }), ` ${v.name} (${v.on})`]),
      ]));
    }
    return rows;
  }

  // Colormap and range of the scalar being shown, if it is one.
  refreshScalarRows(s, container) {
    const q = s.colorQuantity;
    if (!q || q.constructor.kind !== 'scalar') { container.replaceChildren(); return; }
    const lo = el('input', { type: 'number', class: 'tgv-range-min', value: q.range[0], step: 'any' });
    const hi = el('input', { type: 'number', class: 'tgv-range-max', value: q.range[1], step: 'any' });
    const applyRange = () => { if (q.setRange(Number(lo.value), Number(hi.value))) { s.applyColors(); this.actions.changed(s); } };
    lo.addEventListener('change', applyRange);
    hi.addEventListener('change', applyRange);
    container.replaceChildren(
      el('div', { class: 'tgv-row' }, [el('label', { text: 'colormap' }), el('select', {
        class: 'tgv-colormap',
        onchange: (e) => { q.setColormap(e.target.value); s.applyColors(); this.actions.changed(s); },
      }, COLORMAP_NAMES.map((n) => el('option', { value: n, text: n, selected: q.colormap === n })))]),
      el('div', { class: 'tgv-row' }, [el('label', { text: 'range' }), lo, hi, el('button', {
        text: '↺', title: "the file's range (or the data's)",
        onclick: () => { q.resetRange(); lo.value = q.range[0]; hi.value = q.range[1]; s.applyColors(); this.actions.changed(s); },
      })]),
    );
  }

  // ---------------------------------------------------------------- colour bars
  showColorbars(bars) {
    this.colorbars.replaceChildren(...bars.map((b) => {
      const canvas = el('canvas', { width: 180, height: 1 });
      const ctx = canvas.getContext('2d');
      const img = ctx.createImageData(180, 1);
      const c = [0, 0, 0];
      for (let x = 0; x < 180; x++) {
        colormapRGB(b.colormap, x / 179, c);
        img.data.set([c[0] * 255, c[1] * 255, c[2] * 255, 255], 4 * x);
      }
      ctx.putImageData(img, 0, 0);
      const [lo, hi] = b.range;
      const ticks = el('div', { class: 'tgv-ticks' }, [lo, hi].map((v, i) => el('span', {
        text: formatNumber(v, 4), style: `left: ${i === 0 ? 0 : 100}%; transform: translateX(${i === 0 ? '0' : '-100%'})`,
      })));
      return el('div', { class: 'tgv-colorbar' }, [el('div', { text: `${b.title} (${b.colormap})` }), canvas, ticks]);
    }));
  }

  // ---------------------------------------------------------------- pick read-out
  showPick(info) {
    if (!info) { this.pickInfo.hidden = true; return; }
    const rows = [
      ['structure', `${info.structure} (${info.structureKind})`],
      [info.element, String(info.index)],
      ['position', formatVector(info.position)],
    ];
    if (info.vertex) rows.push(['nearest vertex', `${info.vertex.index} ${formatVector(info.vertex.position)}`]);
    if (info.node) rows.push(['nearest node', `${info.node.index} ${formatVector(info.node.position)}`]);
    if (info.nodes) rows.push(['edge nodes', info.nodes.join(' – ')]);
    if (info.cell) rows.push(['cell', `column ${info.cell.column}, row ${info.cell.row}`]);
    for (const q of info.quantities) {
      rows.push([`${q.name} (${q.kind}, ${q.on} ${q.index})`, Array.isArray(q.value) ? formatVector(q.value) : exact(q.value)]);
    }
    this.pickInfo.replaceChildren(el('table', {}, rows.map(([k, v]) => el('tr', {}, [el('td', { text: k }), el('td', { text: v })]))));
    this.pickInfo.hidden = false;
  }

  dispose() {
    this.root.remove();
  }
}
