// The Monaco editor, loaded after the page is up (app.js imports this module once the
// shell works, so Run and the terminal do not wait for Monaco's 3 MB).
import * as monaco from 'monaco-editor/editor/editor.api.js';
// editor.api.js is the bare editor: the widgets the Studio uses come as contributions (the
// full editor.main.js would also bring ~80 languages and the TypeScript service)
import 'monaco-editor/features/codicon/register.js';
import 'monaco-editor/features/bracketMatching/register.js';
import 'monaco-editor/features/caretOperations/register.js';
import 'monaco-editor/features/clipboard/register.js';
import 'monaco-editor/features/comment/register.js';          // Ctrl+/
import 'monaco-editor/features/contextmenu/register.js';
import 'monaco-editor/features/cursorUndo/register.js';
import 'monaco-editor/features/find/register.js';             // Ctrl+F, Ctrl+H
import 'monaco-editor/features/folding/register.js';
import 'monaco-editor/features/fontZoom/register.js';
import 'monaco-editor/features/gotoError/register.js';        // F8 through the markers
import 'monaco-editor/features/gotoLine/register.js';
import 'monaco-editor/features/gotoSymbol/register.js';       // Ctrl+click a definition
import 'monaco-editor/editor/contrib/gotoSymbol/browser/goToCommands.js';   // F12
import 'monaco-editor/features/hover/register.js';            // marker messages, hover service
import 'monaco-editor/features/indentation/register.js';
import 'monaco-editor/features/linesOperations/register.js';
import 'monaco-editor/features/links/register.js';
import 'monaco-editor/features/multicursor/register.js';
import 'monaco-editor/features/parameterHints/register.js';   // signature help
import 'monaco-editor/features/smartSelect/register.js';
import 'monaco-editor/features/snippet/register.js';          // completion items with $0
import 'monaco-editor/features/suggest/register.js';
import 'monaco-editor/editor/contrib/suggest/browser/suggestController.js';  // the completion widget
import 'monaco-editor/features/wordHighlighter/register.js';
import 'monaco-editor/features/wordOperations/register.js';
import 'monaco-editor/features/wordPartOperations/register.js';
import { monarch, languageConfiguration, registerProviders } from './tglang_language.js';

self.MonacoEnvironment = {
  getWorker: () => new Worker(new URL('editor.worker.js', document.baseURI), { type: 'module' }),
};

monaco.languages.register({ id: 'tglang', extensions: ['.tg'], aliases: ['tgLang'] });
monaco.languages.setMonarchTokensProvider('tglang', monarch);
monaco.languages.setLanguageConfiguration('tglang', languageConfiguration);

const rules = (dark) => [
  { token: 'keyword', foreground: dark ? 'C586C0' : 'AF00DB' },
  { token: 'keyword.contextual', foreground: dark ? '9CDCFE' : '0070C1' },
  { token: 'type', foreground: dark ? '4EC9B0' : '267F99' },
  { token: 'namespace', foreground: dark ? '4EC9B0' : '267F99', fontStyle: 'italic' },
  { token: 'constant', foreground: dark ? '569CD6' : '0000FF' },
  { token: 'string.invalid', foreground: 'F44747' },
];
monaco.editor.defineTheme('tglang-dark', { base: 'vs-dark', inherit: true, rules: rules(true), colors: {} });
monaco.editor.defineTheme('tglang-light', { base: 'vs', inherit: true, rules: rules(false), colors: {} });

const uriOf = (path) => monaco.Uri.from({ scheme: 'file', path: '/' + path });
const pathOf = (model) => model.uri.path.slice(1);
const SEVERITY = (category) => (/warning/i.test(category) ? monaco.MarkerSeverity.Warning : monaco.MarkerSeverity.Error);

// host: { onChange(path, text), onRun(), onStop(), onOpen(path) -> bool (a definition in
//         another file: show its tab), getText(path), ask(kind, path, line, col) (language
//         services or null) }
export function createEditor(container, host, { theme }) {
  const editor = monaco.editor.create(container, {
    model: null, theme: theme === 'light' ? 'tglang-light' : 'tglang-dark', automaticLayout: true,
    fontSize: 14, minimap: { enabled: false }, scrollBeyondLastLine: false, tabSize: 4,
    fixedOverflowWidgets: true,
  });
  const viewStates = new Map();
  editor.addCommand(monaco.KeyMod.CtrlCmd | monaco.KeyCode.Enter, () => host.onRun());
  // Esc stops a run, but keeps its editor meaning (closing the suggest widget) otherwise
  editor.addCommand(monaco.KeyCode.Escape, () => host.onStop(), '!suggestWidgetVisible && !findWidgetVisible && !parameterHintsVisible && tgRunning');
  const running = editor.createContextKey('tgRunning', false);
  // go to definition in another project file: the standalone editor only navigates inside
  // its current model, so the Studio opens the file's tab and reveals the place itself
  monaco.editor.registerEditorOpener({
    openCodeEditor(source, resource, selectionOrPosition) {
      const path = resource.path.slice(1);
      if (!host.onOpen(path)) return false;
      if (selectionOrPosition) {
        const pos = 'startLineNumber' in selectionOrPosition
          ? { lineNumber: selectionOrPosition.startLineNumber, column: selectionOrPosition.startColumn } : selectionOrPosition;
        editor.setPosition(pos);
        editor.revealPositionInCenter(pos);
      }
      return true;
    },
  });

  let providers = null;
  // the file's model, made from host.getText(path) (or `text`) the first time
  function modelFor(path, text) {
    let model = monaco.editor.getModel(uriOf(path));
    if (model) return model;
    model = monaco.editor.createModel(text ?? host.getText(path) ?? '', path.endsWith('.tg') ? 'tglang' : 'plaintext', uriOf(path));
    model.onDidChangeContent(() => {
      monaco.editor.setModelMarkers(model, 'tglang-run', []);   // a runtime error is about the old text
      host.onChange(path, model.getValue());
    });
    return model;
  }
  const api = {
    monaco,
    editor,
    setRunning(on) { running.set(on); },
    enableServices() {
      if (providers) return;
      providers = registerProviders(monaco, host.ask, pathOf, (file) => { modelFor(file); return uriOf(file); });
    },
    // a model per project file; the tab bar (app.js) says which one is shown
    open(path, text) {
      const model = modelFor(path, text);
      if (model.getValue() !== text) model.setValue(text);
      const current = editor.getModel();
      if (current === model) return;
      if (current) viewStates.set(pathOf(current), editor.saveViewState());
      editor.setModel(model);
      const state = viewStates.get(path);
      if (state) editor.restoreViewState(state);
      editor.focus();
    },
    // Replaces a file's text as one undoable edit if it has a model (an import rewritten
    // by a rename); a file without a model gets the text when it is opened.
    replaceText(path, text) {
      const model = monaco.editor.getModel(uriOf(path));
      if (!model || model.getValue() === text) return;
      model.pushEditOperations([], [{ range: model.getFullModelRange(), text }], () => null);
    },
    setReadOnly(on) {
      editor.updateOptions({ readOnly: on, readOnlyMessage: { value: 'Read-only: this project is being edited in another Studio tab' } });
    },
    close(path) {
      const model = monaco.editor.getModel(uriOf(path));
      if (editor.getModel() === model) editor.setModel(null);
      model?.dispose();
      viewStates.delete(path);
    },
    // diagnostics: [{category, message, file, line, column, endLine, endColumn}]
    setMarkers(owner, byFile) {
      for (const [file, list] of byFile) {
        const model = monaco.editor.getModel(uriOf(file));
        if (!model) continue;
        monaco.editor.setModelMarkers(model, owner, list.map((d) => {
          const line = Math.max(1, d.line || 1);
          const col = Math.max(1, d.column || 1);
          let endLine = d.endLine || line;
          let endCol = d.endColumn || col;
          if (endLine === line && endCol <= col) {
            const word = model.getWordAtPosition({ lineNumber: line, column: col });
            endCol = word ? word.endColumn : Math.min(col + 1, model.getLineMaxColumn(Math.min(line, model.getLineCount())));
          }
          return { severity: SEVERITY(d.category), message: `${d.category}: ${d.message}`, startLineNumber: line,
            startColumn: col, endLineNumber: endLine, endColumn: endCol, source: 'tglang' };
        }));
      }
    },
    clearMarkers(owner) {
      for (const model of monaco.editor.getModels()) monaco.editor.setModelMarkers(model, owner, []);
    },
    markerCount() {
      return monaco.editor.getModelMarkers({}).length;
    },
    reveal(line, column) {
      const pos = { lineNumber: Math.max(1, line), column: Math.max(1, column || 1) };
      editor.setPosition(pos);
      editor.revealPositionInCenter(pos);
      editor.focus();
    },
    setTheme(t) { monaco.editor.setTheme(t === 'light' ? 'tglang-light' : 'tglang-dark'); },
  };
  return api;
}
