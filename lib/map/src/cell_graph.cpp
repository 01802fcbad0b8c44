#include "dodge/map/cell_graph.hpp"

namespace dodge::map {

CellGraph::CellGraph(const CellGrid& grid) : grid_(&grid), neighbours_(static_cast<std::size_t>(grid.size())) {
  for (CellId id = 0; id < grid.size(); ++id) {
    const Cell c = grid.cell(id);
    auto& n = neighbours_[static_cast<std::size_t>(id)];
    for (int k = 0; k < 4; ++k) {
      const Cell d{c.row + kDRow[static_cast<std::size_t>(k)], c.col + kDCol[static_cast<std::size_t>(k)]};
      n[static_cast<std::size_t>(k)] = (grid.isFree(id) && grid.inside(d) && grid.isFree(grid.id(d))) ? grid.id(d) : kNoCell;
    }
  }
}

std::vector<int> CellGraph::distances(std::span<const CellId> sources, std::span<const std::uint8_t> allowed) const {
  std::vector<int> out;
  std::vector<CellId> queue;
  distances(sources, allowed, out, queue);
  return out;
}

void CellGraph::distances(std::span<const CellId> sources, std::span<const std::uint8_t> allowed,
                          std::vector<int>& out, std::vector<CellId>& queue) const {
  out.assign(static_cast<std::size_t>(size()), kUnreachable);
  queue.resize(static_cast<std::size_t>(size()));
  const auto ok = [&](CellId id) {
    return grid_->isFree(id) && (allowed.empty() || allowed[static_cast<std::size_t>(id)] != 0);
  };
  std::size_t head = 0;
  std::size_t tail = 0;
  for (CellId s : sources) {
    if (s >= 0 && s < size() && ok(s) && out[static_cast<std::size_t>(s)] == kUnreachable) {
      out[static_cast<std::size_t>(s)] = 0;
      queue[tail++] = s;
    }
  }
  while (head < tail) {
    const CellId u = queue[head++];
    const int du = out[static_cast<std::size_t>(u)];
    for (CellId v : neighbours_[static_cast<std::size_t>(u)]) {
      if (v != kNoCell && out[static_cast<std::size_t>(v)] == kUnreachable && ok(v)) {
        out[static_cast<std::size_t>(v)] = du + 1;
        queue[tail++] = v;
      }
    }
  }
}

int CellGraph::components(std::span<const std::uint8_t> allowed, std::vector<int>& label) const {
  label.assign(static_cast<std::size_t>(size()), -1);
  std::vector<CellId> stack;
  int count = 0;
  for (CellId s = 0; s < size(); ++s) {
    const bool in = grid_->isFree(s) && (allowed.empty() || allowed[static_cast<std::size_t>(s)] != 0);
    if (!in || label[static_cast<std::size_t>(s)] != -1) continue;
    label[static_cast<std::size_t>(s)] = count;
    stack.push_back(s);
    while (!stack.empty()) {
      const CellId u = stack.back();
      stack.pop_back();
      for (CellId v : neighbours_[static_cast<std::size_t>(u)]) {
        if (v != kNoCell && label[static_cast<std::size_t>(v)] == -1 &&
            (allowed.empty() || allowed[static_cast<std::size_t>(v)] != 0)) {
          label[static_cast<std::size_t>(v)] = count;
          stack.push_back(v);
        }
      }
    }
    ++count;
  }
  return count;
}

bool CellGraph::isConnected(std::span<const CellId> cells) const {
  if (cells.empty()) return false;
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(size()), 0);
  for (CellId c : cells) {
    if (c < 0 || c >= size() || grid_->blocked(c)) return false;
    mask[static_cast<std::size_t>(c)] = 1;
  }
  const std::vector<int> d = distances(std::span<const CellId>(&cells[0], 1), mask);
  for (CellId c : cells) {
    if (d[static_cast<std::size_t>(c)] == kUnreachable) return false;
  }
  return true;
}

bool CellGraph::freeSpaceConnected() const {
  std::vector<int> label;
  return components({}, label) == 1;
}

}  // namespace dodge::map
