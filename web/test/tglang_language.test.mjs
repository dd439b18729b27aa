// The Studio's tgLang language definition for Monaco (web/src/tglang_language.js): the
// grammar's word lists against docs/language.md, and the providers' mapping of the
// language-service JSON (docs/language_services.md) to Monaco's shapes, with a recording
// stand-in for the monaco namespace (the module takes monaco as a parameter).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { KEYWORDS, TYPES, monarch, registerProviders } from '../src/tglang_language.js';

const languageDoc = fs.readFileSync(new URL('../../docs/language.md', import.meta.url), 'utf8');

test('the grammar knows every reserved word and geometry type of docs/language.md', () => {
  const para = /\*\*Keywords\*\* \(reserved, cannot be identifiers\): ([^.]*)\./s.exec(languageDoc)[1];
  const reserved = [...para.matchAll(/[A-Za-z]+/g)].map((m) => m[0]);
  for (const w of reserved) {
    assert.ok(KEYWORDS.includes(w) || monarch.constants.includes(w), `keyword ${w}`);
  }
  const geometry = /Geometry types \(([^)]*)\)/.exec(languageDoc)[1];
  for (const m of geometry.matchAll(/`([A-Za-z]+)/g)) assert.ok(TYPES.includes(m[1]), `type ${m[1]}`);
});

function fakeMonaco() {
  const providers = {};
  const reg = (name) => (lang, p) => { assert.equal(lang, 'tglang'); providers[name] = p; return { dispose() { delete providers[name]; } }; };
  return {
    providers,
    Range: class { constructor(a, b, c, d) { Object.assign(this, { startLineNumber: a, startColumn: b, endLineNumber: c, endColumn: d }); } },
    languages: {
      CompletionItemKind: { Module: 8, Function: 1, Method: 0, Variable: 4, Field: 3, Class: 5, Constant: 14, TypeParameter: 24, Keyword: 17, Text: 18 },
      CompletionItemInsertTextRule: { InsertAsSnippet: 4 },
      CompletionTriggerKind: { Invoke: 0, TriggerCharacter: 1 },
      registerCompletionItemProvider: reg('completion'),
      registerHoverProvider: reg('hover'),
      registerSignatureHelpProvider: reg('signature'),
      registerDefinitionProvider: reg('definition'),
    },
  };
}
const model = { uri: { path: '/main.tg' }, getWordUntilPosition: () => ({ startColumn: 3, endColumn: 5 }) };
const position = { lineNumber: 4, column: 5 };

test('providers ask the engine with 1-based positions and map its JSON to Monaco', async () => {
  const monaco = fakeMonaco();
  const asked = [];
  const answers = {
    completion: { items: [
      { label: 'vertexCount', kind: 'method', detail: 'surfaceMesh.vertexCount() -> int', documentation: 'Vertex slots.', insertText: 'vertexCount()', insertTextFormat: 'plain' },
      { label: 'edgeSplit', kind: 'method', detail: '', documentation: '', insertText: 'edgeSplit($0)', insertTextFormat: 'snippet' },
      { label: 'sm', kind: 'module', detail: '', documentation: '', insertText: 'sm', insertTextFormat: 'plain' },
      { label: 'tpl', kind: 'keyword', detail: '', documentation: '', insertText: 'tpl {$0}', insertTextFormat: 'snippet' }] },
    hover: { contents: [{ value: '```tglang\nmath::sqrt(double) -> double\n```' }], range: { startLineNumber: 6, startColumn: 24, endLineNumber: 6, endColumn: 28 } },
    signature: { signatures: [{ label: 'helper(int a, double b) -> double', documentation: '', parameters: [{ label: [7, 12] }, { label: [14, 22] }] }], activeSignature: 0, activeParameter: 1 },
    definition: { locations: [{ file: 'lib/util.tg', range: { startLineNumber: 2, startColumn: 6, endLineNumber: 2, endColumn: 12 } }] },
  };
  const opened = [];
  registerProviders(monaco, async (kind, path, line, col) => { asked.push([kind, path, line, col]); return answers[kind]; },
    (m) => m.uri.path.slice(1), (file) => { opened.push(file); return { uri: file }; });

  const c = await monaco.providers.completion.provideCompletionItems(model, position);
  assert.deepEqual(asked.at(-1), ['completion', 'main.tg', 4, 5]);
  assert.equal(c.suggestions.length, 4);
  assert.equal(c.suggestions[0].kind, 0);
  // calls are inserted as their name; `(` accepts them and opens the argument list
  for (const [i, name] of [[0, 'vertexCount'], [1, 'edgeSplit']]) {
    assert.equal(c.suggestions[i].insertText, name);
    assert.equal(c.suggestions[i].insertTextRules, undefined);
    assert.deepEqual(c.suggestions[i].commitCharacters, ['(']);
  }
  assert.equal(c.suggestions[2].kind, 8);
  assert.equal(c.suggestions[2].commitCharacters, undefined);
  assert.equal(c.suggestions[3].insertText, 'tpl {$0}');
  assert.equal(c.suggestions[3].insertTextRules, 4);
  assert.deepEqual({ ...c.suggestions[0].range }, { startLineNumber: 4, startColumn: 3, endLineNumber: 4, endColumn: 5 });

  const h = await monaco.providers.hover.provideHover(model, position);
  assert.equal(h.contents[0].value, answers.hover.contents[0].value);
  assert.deepEqual(h.range, answers.hover.range);

  const s = await monaco.providers.signature.provideSignatureHelp(model, position);
  assert.equal(s.value.activeParameter, 1);
  assert.deepEqual(s.value.signatures[0].parameters[1].label, [14, 22]);

  const d = await monaco.providers.definition.provideDefinition(model, position);
  assert.deepEqual(opened, ['lib/util.tg']);
  assert.deepEqual(d, [{ uri: { uri: 'lib/util.tg' }, range: answers.definition.locations[0].range }]);
});

test('empty answers and a busy engine (null) give Monaco nothing, never an error', async () => {
  const monaco = fakeMonaco();
  const empty = { completion: { items: [] }, hover: { contents: [] }, signature: { signatures: [], activeSignature: 0, activeParameter: 0 }, definition: { locations: [] } };
  for (const answer of [(k) => empty[k], () => null]) {
    const reg = registerProviders(monaco, async (k) => answer(k), (m) => m.uri.path.slice(1), () => null);
    assert.deepEqual((await monaco.providers.completion.provideCompletionItems(model, position)).suggestions, []);
    assert.equal(await monaco.providers.hover.provideHover(model, position), null);
    assert.equal(await monaco.providers.signature.provideSignatureHelp(model, position), null);
    assert.equal(await monaco.providers.definition.provideDefinition(model, position), null);
    reg.dispose();
    assert.deepEqual(Object.keys(monaco.providers), []);
  }
});

test('trigger characters: `.` after a value, `::` and `import "` open the list; `:`, `1.` and other quotes do not', async () => {
  const monaco = fakeMonaco();
  let asked = 0;
  registerProviders(monaco, async () => { asked++; return { items: [{ label: 'area', kind: 'method', insertText: 'area()', insertTextFormat: 'plain' }] }; },
    (m) => m.uri.path.slice(1), () => null);
  const at = (line, ch) => monaco.providers.completion.provideCompletionItems(
    { ...model, getLineContent: () => line }, { lineNumber: 1, column: line.length + 1 }, { triggerKind: 1, triggerCharacter: ch });
  for (const [line, ch] of [['m.', '.'], ['sm::', ':'], ['import "', '"'], ['x = f(a).', '.']]) {
    assert.equal((await at(line, ch)).suggestions.length, 1, line);
  }
  for (const [line, ch] of [['for x :', ':'], ['double d = 1.', '.'], ['print("', '"']]) {
    assert.deepEqual((await at(line, ch)).suggestions, [], line);
  }
  assert.equal(asked, 4);
});
