// A FIFO queue on a power-of-two ring that grows when full: the fast engine's per-object queues
// (a lane's objects, the groups in flight), whose lengths the FIFOs bound, without std::deque's
// per-element indexing cost.
#pragma once

#include <cstddef>
#include <vector>

namespace raycross {

template <class T>
class Ring {
 public:
  bool empty() const { return m_size == 0; }
  std::size_t size() const { return m_size; }
  T& front() { return m_items[m_head]; }
  T& operator[](std::size_t i) { return m_items[(m_head + i) & m_mask]; }
  void push_back(const T& v) {
    if (m_items.empty() || m_size > m_mask) grow();
    m_items[(m_head + m_size) & m_mask] = v;
    ++m_size;
  }
  void pop_front() {
    m_head = (m_head + 1) & m_mask;
    --m_size;
  }

 private:
  void grow() {
    std::vector<T> bigger(m_items.empty() ? 8 : 2 * m_items.size());
    for (std::size_t i = 0; i < m_size; ++i) bigger[i] = (*this)[i];
    m_items.swap(bigger);
    m_mask = m_items.size() - 1;
    m_head = 0;
  }
  std::vector<T> m_items;
  std::size_t m_head = 0, m_size = 0;
  std::size_t m_mask = 0;  // kept: a vector's size divides by the element's size
};

}  // namespace raycross
