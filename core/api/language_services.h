// Editor language services computed by the real front end: completion, hover, signature
// help and go-to-definition at a position of a file, as JSON strings shaped for Monaco's
// providers (docs/language_services.md). Each call reads the file and its imports through
// `readFile` (unsaved editor buffers), parses with the parser's error recovery and checks
// whatever parsed, so broken code still gets answers. Any bad input (a position outside the
// file, an unreadable file) gives an empty result, never an exception.
#pragma once
#include <string>

#include "api/source_loader.h"
#include "runtime/registry.h"

namespace tg {

struct ServiceRequest {
  std::string path;     // the file the position is in (imports resolve relative to it)
  ReadFileFn readFile;  // empty: the filesystem
  int line = 0;         // 1-based
  int column = 0;       // 1-based, in characters (UTF-8 code points), as diagnostics count
  const Registry* registry = nullptr;  // nullptr: the standard library
};

// {"items": [{"label", "kind", "detail", "documentation", "insertText", "insertTextFormat"}]}
std::string completionJson(const ServiceRequest& rq);
// {"contents": [{"value": markdown}...], "range": {...}}; {"contents": []} if nothing
std::string hoverJson(const ServiceRequest& rq);
// {"signatures": [{"label", "documentation", "parameters": [{"label": [from, to]}]}],
//  "activeSignature", "activeParameter"}
std::string signatureHelpJson(const ServiceRequest& rq);
// {"locations": [{"file", "range": {...}}]}
std::string definitionJson(const ServiceRequest& rq);

}  // namespace tg
