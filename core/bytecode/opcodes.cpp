// Opcode metadata generated from the TG_OPCODES X-macro (see opcodes.h).
#include "bytecode/opcodes.h"

#include <cstring>

namespace tg {

namespace {

constexpr OpInfo kOpTable[] = {
#define TG_OP_INFO(name, operands, doc) OpInfo{#name, operands, doc},
    TG_OPCODES(TG_OP_INFO)
#undef TG_OP_INFO
};

constexpr int kOpCount = static_cast<int>(Op::COUNT_);
static_assert(sizeof(kOpTable) / sizeof(kOpTable[0]) == static_cast<size_t>(kOpCount),
              "opcode table out of sync with enum Op");

constexpr int kOperandCounts[] = {
#define TG_OP_COUNT(name, operands, doc) static_cast<int>(sizeof(operands) - 1),
    TG_OPCODES(TG_OP_COUNT)
#undef TG_OP_COUNT
};

const OpInfo kInvalidOp{"<invalid>", "", "not an opcode"};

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

}  // namespace tg
