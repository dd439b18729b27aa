// call_cost: the cost of one call through a function pointer that returns a 16-byte value
// with a destructor (the shape of a tgVM native call), natively and under Node:
//   g++ -O2 call_cost.cpp -o /tmp/call_cost && /tmp/call_cost
//   NODE_PATH=/usr/share/nodejs em++ -O2 -fwasm-exceptions -sWASM_ASYNC_COMPILATION=0 \
//     -sENVIRONMENT=node call_cost.cpp -o /tmp/call_cost.js && node /tmp/call_cost.js
// Measured 2026-12-14 (2-core EPYC, Node 20): 2.7 ns natively, 7.3 ns under Node (5.9 ns
// with --no-liftoff), with or without the try block and wasm exceptions.
#include <chrono>
#include <cstdio>
#include <cstdint>
#include <vector>
#include <stdexcept>
struct Obj { uint32_t refs = 1; int kind = 3; std::vector<int> items; };
struct Val { int tag = 0; union { int64_t i; Obj* o; } u; Val() { u.i = 0; } ~Val() { if (tag == 9 && --u.o->refs == 0) delete u.o; }
  Val(Val&& v) noexcept : tag(v.tag), u(v.u) { v.tag = 0; } Val& operator=(Val&& v) noexcept { if (this != &v) { this->~Val(); tag = v.tag; u = v.u; v.tag = 0; } return *this; } };
using Fn = Val (*)(void*, Val*, int);
__attribute__((noinline)) Val fsize(void*, Val* a, int n) {
  if (n < 1) throw std::runtime_error("few");
  if (a[0].tag != 9) throw std::runtime_error("type");
  Val r; r.tag = 1; r.u.i = (int64_t)a[0].u.o->items.size(); return r; }
int main() {
  Fn fns[2] = {fsize, fsize};
  volatile int k = 0;
  Obj* o = new Obj; o->items = {1, 2, 3};
  Val stack[8]; stack[0].tag = 9; stack[0].u.o = o; o->refs++;
  for (int rep = 0; rep < 5; ++rep) {
    auto t0 = std::chrono::steady_clock::now();
    int64_t s = 0;
    try {
      for (int i = 0; i < 10000000; ++i) { Val r = fns[k](nullptr, stack, 1); s += r.u.i; }
    } catch (...) { return 1; }
    auto t1 = std::chrono::steady_clock::now();
    std::printf("%.2f ns/call (s=%lld)\n", std::chrono::duration<double, std::nano>(t1 - t0).count() / 1e7, (long long)s);
  }
}
