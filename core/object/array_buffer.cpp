#include "object/array_buffer.h"

#include <mutex>

namespace tg {

namespace {
std::mutex& viewMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

void ArrayView::attach(Value owner, ViewedMemory* memory) {
  std::lock_guard<std::mutex> lock(viewMutex());
  owner_ = std::move(owner);
  memory_ = memory;
  memory->views_.push_back(this);
  viewing_.store(true, std::memory_order_release);
}

Value ArrayView::detachLocked(bool copy) {
  if (!viewing_.load(std::memory_order_relaxed)) return Value();
  if (copy) copyViewed();  // may throw (out of memory): the view is then left as it was
  auto& views = memory_->views_;
  views.erase(std::find(views.begin(), views.end(), this));
  memory_ = nullptr;
  viewing_.store(false, std::memory_order_release);
  return std::move(owner_);
}

Value ArrayView::viewOwner() const {
  std::lock_guard<std::mutex> lock(viewMutex());
  return viewing_.load(std::memory_order_relaxed) ? owner_ : Value();
}

void ArrayView::detach(bool copy) {
  Value owner;  // dropped after the lock: the last reference may free the owner
  std::lock_guard<std::mutex> lock(viewMutex());
  owner = detachLocked(copy);
}

ViewedMemory::~ViewedMemory() {
  // Views keep their owner alive, so normally none is left here; should one be (a buffer
  // outside the tgLang heap), it must not keep pointing into memory that is going.
  std::vector<Value> owners;
  std::lock_guard<std::mutex> lock(viewMutex());
  while (!views_.empty()) owners.push_back(views_.back()->detachLocked(false));
}

void ViewedMemory::detachViews() {
  std::vector<Value> owners;  // this object itself, held by the caller; dropped unlocked
  std::lock_guard<std::mutex> lock(viewMutex());
  while (!views_.empty()) owners.push_back(views_.back()->detachLocked(true));
}

bool ViewedMemory::hasViews() const {
  std::lock_guard<std::mutex> lock(viewMutex());
  return !views_.empty();
}

}  // namespace tg
