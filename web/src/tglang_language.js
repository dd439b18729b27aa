// tgLang for Monaco: the Monarch grammar (keywords and types from docs/language.md) and the
// language providers, which ask the real compiler (engine.services: completion, hover,
// signature, definition; JSON shapes in docs/language_services.md).

// docs/language.md section 1: reserved words
export const KEYWORDS = ['import', 'as', 'module', 'extendModule', 'extend', 'special', 'func', 'cached',
  'return', 'if', 'elif', 'else', 'for', 'parfor', 'from', 'to', 'through', 'by', 'when', 'while', 'break',
  'continue', 'throw', 'try', 'catch', 'test', 'print', 'with'];
// built-in and geometry type names (contextual, but coloured as types)
export const TYPES = ['int', 'double', 'bool', 'string', 'none', 'array', 'collection', 'table', 'error',
  'pointCloud', 'surfaceMesh', 'volumeMesh', 'curveNetwork', 'lineGrid', 'squareGrid', 'cubeGrid', 'fdmGrid',
  'plot', 'ifile', 'ofile'];
// contextual words (zip, enumerate, grid, init, self, empty)
export const CONTEXTUAL = ['zip', 'enumerate', 'grid', 'init', 'self', 'empty'];

export const monarch = {
  defaultToken: '',
  keywords: KEYWORDS,
  typeKeywords: TYPES,
  contextual: CONTEXTUAL,
  constants: ['true', 'false', 'none'],
  operators: ['=', '==', '!=', '<', '<=', '>', '>=', '&&', '||', '!', '+', '-', '*', '/', '%', '**', '::', '->'],
  symbols: /[=><!~?:&|+\-*\/\^%]+/,
  escapes: /\\[nt"\\]/,
  tokenizer: {
    root: [
      [/[A-Za-z_][A-Za-z0-9_]*(?=\s*::)/, 'namespace'],
      [/[A-Za-z_][A-Za-z0-9_]*/, {
        cases: {
          '@constants': 'constant', '@keywords': 'keyword', '@typeKeywords': 'type',
          '@contextual': 'keyword.contextual', '@default': 'identifier',
        },
      }],
      { include: '@whitespace' },
      [/[{}()[\]]/, '@brackets'],
      [/@symbols/, { cases: { '@operators': 'operator', '@default': '' } }],
      [/\d*\.\d+([eE][-+]?\d+)?/, 'number.float'],
      [/\d+[eE][-+]?\d+/, 'number.float'],
      [/\d+\.(?![A-Za-z_])/, 'number.float'],
      [/\d+/, 'number'],
      [/[;,.]/, 'delimiter'],
      [/"([^"\\]|\\.)*$/, 'string.invalid'],   // not closed on its line: a Syntax error
      [/"/, 'string', '@string'],
    ],
    string: [
      [/[^\\"]+/, 'string'],
      [/@escapes/, 'string.escape'],
      [/\\./, 'string.escape.invalid'],
      [/"/, 'string', '@pop'],
    ],
    whitespace: [
      [/[ \t\r\n]+/, ''],
      [/\/\*/, 'comment', '@comment'],   // block comments do not nest
      [/\/\/.*$/, 'comment'],
    ],
    comment: [
      [/[^*]+/, 'comment'],
      [/\*\//, 'comment', '@pop'],
      [/\*/, 'comment'],
    ],
  },
};

export const languageConfiguration = {
  comments: { lineComment: '//', blockComment: ['/*', '*/'] },
  brackets: [['{', '}'], ['[', ']'], ['(', ')']],
  autoClosingPairs: [{ open: '{', close: '}' }, { open: '[', close: ']' }, { open: '(', close: ')' },
    { open: '"', close: '"', notIn: ['string', 'comment'] }],
  surroundingPairs: [{ open: '{', close: '}' }, { open: '[', close: ']' }, { open: '(', close: ')' }, { open: '"', close: '"' }],
  indentationRules: { increaseIndentPattern: /\{[^}]*$/, decreaseIndentPattern: /^\s*\}/ },
};

// Providers over `ask(kind, path, line, col)` -> the JSON of docs/language_services.md
// (or null when the engine is busy or has no services). `pathOf(model)` is the project path;
// `uriFor(file)` the Monaco URI of a project file (with a model, so Monaco can go there).
export function registerProviders(monaco, ask, pathOf, uriFor) {
  const K = monaco.languages.CompletionItemKind;
  const kinds = {
    module: K.Module, function: K.Function, method: K.Method, variable: K.Variable, parameter: K.Variable,
    field: K.Field, class: K.Class, constant: K.Constant, type: K.TypeParameter, keyword: K.Keyword,
  };
  const disposables = [];
  // Typing `.` after a value, `::` after a module alias or `"` after `import` opens the list
  // (no Ctrl+Space needed); a `:` alone, a decimal point or any other quote does not.
  const triggered = (model, position, ch) => {
    const before = model.getLineContent(position.lineNumber).slice(0, position.column - 1);
    if (ch === ':') return before.endsWith('::');
    if (ch === '"') return /\bimport\s+"$/.test(before);
    if (ch === '.') return !/(^|[^A-Za-z0-9_])\d+\.$/.test(before);
    return true;
  };
  // A function or method is inserted as its name: `(` then opens the argument list (Monaco
  // closes it, signature help shows the parameters), so a habitual `(` after accepting
  // `area` gives `area()`, never `area()(` or `area(()`. Typing `(` while the list is open
  // accepts the selected name too.
  const isCall = (it) => (it.kind === 'function' || it.kind === 'method') && /^[A-Za-z_][A-Za-z0-9_]*\(/.test(it.insertText ?? '');
  disposables.push(monaco.languages.registerCompletionItemProvider('tglang', {
    triggerCharacters: ['.', ':', '"'],
    async provideCompletionItems(model, position, context) {
      if (context?.triggerKind === monaco.languages.CompletionTriggerKind.TriggerCharacter &&
        !triggered(model, position, context.triggerCharacter)) return { suggestions: [] };
      const answer = await ask('completion', pathOf(model), position.lineNumber, position.column);
      if (!answer?.items) return { suggestions: [] };
      const word = model.getWordUntilPosition(position);
      const range = new monaco.Range(position.lineNumber, word.startColumn, position.lineNumber, word.endColumn);
      return {
        suggestions: answer.items.map((it) => {
          const call = isCall(it);
          return {
            label: it.label,
            kind: kinds[it.kind] ?? K.Text,
            detail: it.detail,
            documentation: it.documentation,
            insertText: call ? it.label : (it.insertText ?? it.label),
            insertTextRules: !call && it.insertTextFormat === 'snippet'
              ? monaco.languages.CompletionItemInsertTextRule.InsertAsSnippet : undefined,
            commitCharacters: call ? ['('] : undefined,
            range,
          };
        }),
      };
    },
  }));
  disposables.push(monaco.languages.registerHoverProvider('tglang', {
    async provideHover(model, position) {
      const answer = await ask('hover', pathOf(model), position.lineNumber, position.column);
      if (!answer?.contents?.length) return null;
      return { contents: answer.contents, range: answer.range };
    },
  }));
  disposables.push(monaco.languages.registerSignatureHelpProvider('tglang', {
    signatureHelpTriggerCharacters: ['(', ','],
    signatureHelpRetriggerCharacters: [','],
    async provideSignatureHelp(model, position) {
      const answer = await ask('signature', pathOf(model), position.lineNumber, position.column);
      if (!answer?.signatures?.length) return null;
      return { value: answer, dispose() {} };
    },
  }));
  disposables.push(monaco.languages.registerDefinitionProvider('tglang', {
    async provideDefinition(model, position) {
      const answer = await ask('definition', pathOf(model), position.lineNumber, position.column);
      if (!answer?.locations?.length) return null;
      return answer.locations.map((loc) => ({ uri: uriFor(loc.file), range: loc.range }));
    },
  }));
  return { dispose: () => disposables.forEach((d) => d.dispose()) };
}
