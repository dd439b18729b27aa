// The element storage of an array: its own buffer, or a view of memory another object owns.
//
// Geometry objects keep their data in the layout arrays use (a mesh's positions are V x 3
// doubles), so `mesh.positionsArray()` can hand out that memory without copying it. A
// view keeps its owner alive (the owner Value) and is copy-on-write on both sides:
//
// - writing into the view (any non-const access) first copies the viewed elements into
//   the array's own buffer;
// - the owner calls ViewedMemory::detachViews() before it changes or moves the viewed
//   memory (an edit, a reallocation), which gives every view its own copy first.
//
// So a view reads exactly like a copy taken when it was made, and costs nothing until one
// side writes. Const access never copies; the interpreter's loads use it.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "object/huge_pages.h"
#include "object/value.h"

namespace tg {

class ViewedMemory;

// The part of a view that does not depend on the element type: its owner and the link
// through which the owner detaches it. Bookkeeping is under one process-wide mutex (views
// are made and detached rarely; parfor workers may write the same view at once).
class ArrayView {
 public:
  virtual ~ArrayView() = default;
  bool isView() const { return viewing_.load(std::memory_order_acquire); }
  // The object whose memory this views (none when not a view): a binding may read what the
  // data is (an fdm grid's field knows its grid's extent).
  Value viewOwner() const;

 protected:
  ArrayView() = default;
  ArrayView(const ArrayView&) = delete;
  ArrayView& operator=(const ArrayView&) = delete;

  void attach(Value owner, ViewedMemory* memory);  // registers with memory
  // Unless another thread got there first: copyViewed() (when copy is true), then
  // unregister and drop the owner.
  void detach(bool copy = true);
  Value detachLocked(bool copy);  // the same with the mutex held; returns the owner to drop
  // Fills the own buffer from the view and forgets the view pointer.
  virtual void copyViewed() = 0;

  std::atomic<bool> viewing_{false};

 private:
  friend class ViewedMemory;
  Value owner_;
  ViewedMemory* memory_ = nullptr;
};

// Mixin for objects whose memory arrays may view (a mesh, a point cloud).
class ViewedMemory {
 public:
  ViewedMemory() = default;
  ViewedMemory(const ViewedMemory&) = delete;
  ViewedMemory& operator=(const ViewedMemory&) = delete;
  ~ViewedMemory();

  // Gives every view of this object's memory its own copy; call before changing or
  // moving memory that a view may point into.
  void detachViews();
  bool hasViews() const;

 private:
  friend class ArrayView;
  std::vector<ArrayView*> views_;
};

template <class T>
class ArrayBuffer final : public ArrayView {
 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  ArrayBuffer() = default;
  ~ArrayBuffer() override {
    if (isView()) detach(false);
  }

  size_t size() const { return isView() ? viewSize_ : own_.size(); }
  bool empty() const { return size() == 0; }

  // Reads: never copy. One load, as for a plain vector (the interpreter's element loads
  // depend on it): ptr_ is the view or the own buffer, whichever holds the elements.
  const T* data() const { return ptr_.load(std::memory_order_acquire); }
  const T* cdata() const { return data(); }  // a read through a non-const array
  const T& operator[](size_t k) const { return data()[k]; }
  const T* begin() const { return data(); }
  const T* end() const { return data() + size(); }
  const T& front() const { return data()[0]; }
  const T& back() const { return data()[size() - 1]; }

  // Writes: a view becomes an own copy first.
  T* data() { own(); return own_.data(); }
  T& operator[](size_t k) { own(); return own_[k]; }
  T* begin() { own(); return own_.data(); }
  T* end() { own(); return own_.data() + own_.size(); }
  T& back() { own(); return own_.back(); }

  // Whole-content replacement drops the view without copying it.
  void assign(size_t n, const T& x) { forget(); own_.assign(n, x); sync(); }
  template <class It>
  void assign(It first, It last) { forget(); own_.assign(first, last); sync(); }
  ArrayBuffer& operator=(std::vector<T> v) { forget(); own_ = std::move(v); sync(); return *this; }
  void clear() { forget(); own_.clear(); sync(); }

  void resize(size_t n, const T& fill = T()) { own(); own_.resize(n, fill); sync(); }
  void reserve(size_t n) { own(); reserveHuge(own_, n); sync(); }
  void push_back(const T& x) { own(); pushBackHuge(own_, x); sync(); }
  void swap(ArrayBuffer& o) { own(); o.own(); own_.swap(o.own_); sync(); o.sync(); }

  // Makes this (empty, own) buffer a view of n elements at p, kept alive by owner.
  void setView(const T* p, size_t n, Value owner, ViewedMemory* memory) {
    own_.clear();
    own_.shrink_to_fit();
    view_ = p;
    viewSize_ = n;
    ptr_.store(p, std::memory_order_release);
    attach(std::move(owner), memory);
  }

  friend bool operator==(const ArrayBuffer& a, const ArrayBuffer& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
  }
  friend bool operator==(const ArrayBuffer& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
  }

 private:
  void own() {
    if (__builtin_expect(isView(), 0)) detach();
  }
  void forget() {
    if (isView()) detach(false);  // the content is about to be replaced: nothing to copy
    sync();
  }
  void copyViewed() override {
    reserveHuge(own_, viewSize_);
    own_.assign(view_, view_ + viewSize_);
    sync();  // readers on other threads see the same elements either way
  }
  void sync() { ptr_.store(own_.data(), std::memory_order_release); }

  std::vector<T> own_;
  std::atomic<const T*> ptr_{nullptr};
  const T* view_ = nullptr;
  size_t viewSize_ = 0;
};

}  // namespace tg
