// Opcode metadata generated from the TG_OPCODES X-macro (see opcodes.h).
#include "bytecode/opcodes.h"

#include <cstring>

namespace tg {

namespace {

constexpr OpInfo kOpTable[] = {
#define TG_OP_INFO(name, operands, pops, perCount, pushes, doc) \
  OpInfo{#name, operands, pops, perCount, pushes, doc},
    TG_OPCODES(TG_OP_INFO)
#undef TG_OP_INFO
};

constexpr int kOpCount = static_cast<int>(Op::COUNT_);
static_assert(sizeof(kOpTable) / sizeof(kOpTable[0]) == static_cast<size_t>(kOpCount),
              "opcode table out of sync with enum Op");

constexpr int kOperandCounts[] = {
#define TG_OP_COUNT(name, operands, pops, perCount, pushes, doc) static_cast<int>(sizeof(operands) - 1),
    TG_OPCODES(TG_OP_COUNT)
#undef TG_OP_COUNT
};

const OpInfo kInvalidOp{"<invalid>", "", 0, 0, 0, "not an opcode"};

// Variable stack effects are counted by the C operand, so an opcode has at most one.
constexpr bool atMostOneCount(const char* kinds) {
  int n = 0;
  for (; *kinds; ++kinds) n += *kinds == 'C';
  return n <= 1;
}
#define TG_OP_CHECK(name, operands, pops, perCount, pushes, doc)                     \
  static_assert(atMostOneCount(operands) && (perCount == 0 || sizeof(operands) > 1), \
                #name ": PER_C needs exactly one C operand");
TG_OPCODES(TG_OP_CHECK)
#undef TG_OP_CHECK

}  // namespace

const OpInfo& opInfo(Op op) {
  const int i = static_cast<int>(op);
  if (i < 0 || i >= kOpCount) return kInvalidOp;
  return kOpTable[i];
}

int opOperandCount(Op op) {
  const int i = static_cast<int>(op);
  if (i < 0 || i >= kOpCount) return 0;
  return kOperandCounts[i];
}

StackEffect opStackEffect(Op op, const int32_t* operands, int numOperands) {
  const OpInfo& info = opInfo(op);
  StackEffect e{info.pops, info.pushes};
  if (info.popsPerCount != 0) {
    int64_t count = -1;
    for (int k = 0; info.operands[k]; ++k)
      if (info.operands[k] == 'C' && k < numOperands) count = operands[k];
    if (count < 0) count = 0;  // missing or negative C: the verifier rejects it separately
    e.pops += static_cast<int64_t>(info.popsPerCount) * count;
  }
  return e;
}

}  // namespace tg
