#include "cli/repl.h"

#include <cstdlib>
#include <iostream>
#include <string>
#include <unistd.h>

#include "api/engine.h"
#include "api/repl_session.h"

namespace {

const char* kBanner =
    "\n"
    "******************************************************\n"
    "*                >>> t g L a n g <<<                 *\n"
    "* A DSL for scientific computing and mesh processing *\n"
    "******************************************************\n"
    "\n"
    "Interactive REPL mode. Type :help for commands, :q to exit.\n";

// The terminal's own commands, after the session's (ReplSession::helpText).
const char* kTerminalHelp =
    "  :q         quit (also :quit, end of input)\n"
    "  !CMD       run CMD in the shell\n";

}  // namespace

int runRepl(const std::vector<std::string>& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::cout << "usage: tglang repl\n" << tg::ReplSession::helpText() << kTerminalHelp;
    return 0;
  }
  bool tty = isatty(0);
  std::cout << kBanner;
  tg::ReplSession session([](std::string_view s) { std::cout << s << std::flush; }, tg::defaultThreadCount());
  std::string line;
  for (;;) {
    std::cout << ">> " << std::flush;
    if (!std::getline(std::cin, line)) break;
    if (!tty) std::cout << line << "\n";
    if (line.empty()) continue;
    if (line == ":q" || line == ":quit" || line == ":exit") break;
    std::string reply;
    if (session.command(line, reply)) {
      std::cout << reply << (line == ":help" ? kTerminalHelp : "");
      continue;
    }
    if (line[0] == '!') {
      std::cout.flush();
      int rc = std::system(line.c_str() + 1);
      (void)rc;
      continue;
    }
    if (line[0] == ':') {
      std::cout << "unknown command " << line << " (try :help)\n";
      continue;
    }
    std::string input = line;
    while (!tg::ReplSession::isComplete(input)) {
      std::cout << ".. " << std::flush;
      if (!std::getline(std::cin, line)) break;
      if (!tty) std::cout << line << "\n";
      input += "\n" + line;
    }
    session.eval(input, [](std::string_view s) { std::cout << s << std::flush; });
  }
  std::cout << "\n";
  return 0;
}
