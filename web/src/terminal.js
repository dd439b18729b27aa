// The terminal (xterm.js): program output, errors coloured by category, file:line:col links
// that jump into the editor, and a REPL line editor with history over the engine's repl.
import { Terminal } from '@xterm/xterm';
import { FitAddon } from '@xterm/addon-fit';

const ESC = '\x1b[';
const COLORS = {
  tgInterrupt: '33', 'Syntax error': '33', 'Type error': '35', 'Name error': '35',
  tgTypeError: '35', tgIndexError: '31', tgValueError: '31', tgRuntimeError: '31', tgIOError: '31',
};
export const ansi = (code, text) => `${ESC}${code}m${text}${ESC}0m`;

// Colours each "... CATEGORY: message" line of error text by its category.
export function colourErrors(text) {
  return text.replace(/^(.*?)(\b(?:tg[A-Za-z]+|Syntax error|Type error|Name error|Import error|[A-Z][a-z]+ error))(:.*)$/gm,
    (all, pre, category, rest) => `${pre}${ansi(`1;${COLORS[category] ?? '31'}`, category)}${ansi(COLORS[category] ?? '31', rest)}`);
}

const THEMES = {
  dark: { background: '#1e1e1e', foreground: '#d4d4d4', cursor: '#d4d4d4', selectionBackground: '#264f78' },
  light: { background: '#ffffff', foreground: '#1e1e1e', cursor: '#1e1e1e', selectionBackground: '#add6ff',
    yellow: '#9a6700', brightYellow: '#9a6700' },
};

// host: { onLink(file, line, col), replEval(input) -> Promise, replComplete(text) -> Promise<bool>,
//         onInterrupt() (Ctrl+C while a REPL input runs), isFile(path) -> bool }
export function createTerminal(container, host, { theme }) {
  const term = new Terminal({ convertEol: true, fontSize: 13, scrollback: 5000, theme: THEMES[theme] ?? THEMES.dark,
    fontFamily: 'ui-monospace, Menlo, Consolas, monospace', allowProposedApi: false });
  const fit = new FitAddon();
  term.loadAddon(fit);
  term.open(container);
  const refit = () => { try { fit.fit(); } catch { /* hidden */ } };
  new ResizeObserver(refit).observe(container);
  refit();

  // file:line:col (and file:line) in any output line jumps to the editor
  term.registerLinkProvider({
    provideLinks(y, callback) {
      const line = term.buffer.active.getLine(y - 1)?.translateToString(true) ?? '';
      const links = [];
      for (const m of line.matchAll(/([A-Za-z0-9_./-]+\.tg):(\d+)(?::(\d+))?/g)) {
        if (!host.isFile(m[1])) continue;
        links.push({
          text: m[0],
          range: { start: { x: m.index + 1, y }, end: { x: m.index + m[0].length, y } },
          activate: () => host.onLink(m[1], Number(m[2]), Number(m[3] ?? 1)),
          decorations: { underline: true, pointerCursor: true },
        });
      }
      callback(links);
    },
  });

  // ---- REPL mode: a small line editor (xterm has none); multi-line while brackets are open
  const history = [];
  let replOn = false;
  let line = '';
  let cursor = 0;
  let pending = '';        // earlier lines of an input still open
  let historyIndex = 0;
  let evaluating = false;
  const prompt = () => (pending ? '... ' : 'tg> ');
  const redraw = () => {
    term.write(`\r${ESC}2K${ansi('32', prompt())}${line}`);
    if (cursor < line.length) term.write(`${ESC}${line.length - cursor}D`);
  };

  // Keys are handled one after another: what is typed while an input runs is kept and
  // applied after it (type-ahead), except Ctrl+C, which stops the input at once.
  let keys = Promise.resolve();
  term.onData((data) => {
    if (!replOn) return;
    if (evaluating && data === '\x03') { host.onInterrupt(); return; }
    keys = keys.then(() => onKey(data)).catch(() => {});
  });
  async function onKey(data) {
    if (!replOn) return;
    if (data === '\r') {
      term.write('\r\n');
      const text = pending + line;
      if (!(await host.replComplete(text))) { pending = text + '\n'; line = ''; cursor = 0; redraw(); return; }
      pending = '';
      line = '';
      cursor = 0;
      if (text.trim()) { history.push(text); historyIndex = history.length; }
      evaluating = true;
      try { await host.replEval(text); } finally { evaluating = false; }
      if (replOn) redraw();
      return;
    }
    for (const ch of data.length > 1 && !data.startsWith(ESC) && data.includes('\r') ? data : []) {
      // a paste with line breaks: one key at a time
      await onKey(ch);
    }
    if (data.length > 1 && !data.startsWith(ESC) && data.includes('\r')) return;
    if (data === '\x7f') { if (cursor > 0) { line = line.slice(0, cursor - 1) + line.slice(cursor); cursor--; } }
    else if (data === '\x03') { pending = ''; line = ''; cursor = 0; term.write('^C\r\n'); }
    else if (data === `${ESC}A`) { if (historyIndex > 0) { line = history[--historyIndex]; cursor = line.length; } }
    else if (data === `${ESC}B`) {
      if (historyIndex < history.length) historyIndex++;
      line = history[historyIndex] ?? '';
      cursor = line.length;
    } else if (data === `${ESC}D`) { cursor = Math.max(0, cursor - 1); }
    else if (data === `${ESC}C`) { cursor = Math.min(line.length, cursor + 1); }
    else if (data.startsWith(ESC)) { return; }
    else {
      const printable = data.replace(/[\x00-\x1f]/g, (c) => (c === '\t' ? '    ' : ''));
      line = line.slice(0, cursor) + printable + line.slice(cursor);
      cursor += printable.length;
    }
    redraw();
  }

  // xterm parses a few MB a second; what is waiting beyond PENDING_LIMIT is dropped with a
  // note (the worker already limits the rate; this guards the page if rendering is slow)
  const PENDING_LIMIT = 4 << 20;
  let unparsed = 0;   // characters handed to xterm and not parsed yet
  let dropped = 0;
  const write = (text) => {
    if (unparsed > PENDING_LIMIT) { dropped += text.length; return; }
    if (dropped) { text = ansi('2', `\n[... ${dropped.toLocaleString('en')} bytes not shown ...]\n`) + text; dropped = 0; }
    unparsed += text.length;
    term.write(text, () => { unparsed -= text.length; });
  };

  return {
    term,
    write,
    writeError: (text) => write(colourErrors(text)),
    info: (text) => term.write(ansi('2', text) + '\r\n'),
    clear: () => { term.clear(); term.write(`\r${ESC}2K`); },
    setTheme: (t) => { term.options.theme = THEMES[t] ?? THEMES.dark; },
    get replMode() { return replOn; },
    setReplMode(on) {
      replOn = on;
      if (on) {
        term.write(ansi('2', 'tgLang REPL: each input sees the earlier ones; :help, :modules, :types; Ctrl+C stops') + '\r\n');
        line = ''; pending = ''; cursor = 0;
        redraw();
        term.focus();
      } else {
        term.write('\r\n');
      }
    },
    // output arriving while the prompt is shown goes above it
    replOutput(text, isError) { write(isError ? colourErrors(text) : text); },
    refit,
  };
}
