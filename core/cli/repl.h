// `tglang repl`: the interactive loop of section 6.3.6 on a terminal.
#pragma once
#include <string>
#include <vector>

int runRepl(const std::vector<std::string>& args);
