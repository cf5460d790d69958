// Slab decomposition of a grid along its first (slowest) axis: which slabs a rank owns, its halo,
// and the communication a decomposed solver and its writer need (halo, reductions, relays).
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace hjtab::hjb {

// Rank `rank` of `size` owns slabs [begin, end) of axis 0 and keeps `halo` more on each side;
// its local arrays hold window() slabs of `slab` nodes, owned ones from local slab `halo` on.
struct SlabLayout {
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::size_t n0 = 0, slab = 0;
  std::size_t begin = 0, end = 0;
  std::size_t halo = 0;
  bool periodic = false;
  int rank = 0, size = 1;
  std::size_t min_owned = 0;  // fewest slabs any rank owns (bounds the halo)

  std::size_t owned() const { return end - begin; }
  std::size_t window() const { return owned() + 2 * halo; }
  // Local slab holding global slab g (periodic: wrapped), kNone when the window lacks it.
  std::size_t local(std::size_t g) const;
};

// Even split of n0 slabs over `size` ranks (the first n0 % size get one more); throws
// hjtab::Error(kInvalidArgument) when some rank would own none.
SlabLayout partition_slabs(std::size_t n0, std::size_t slab, int rank, int size, bool periodic);
// Sets the halo; throws when it exceeds a neighbour's owned slabs (exchange is neighbour-only).
void set_halo(SlabLayout& layout, std::size_t halo, const char* solver);

// The collective operations of a decomposed solve; every rank calls each one in the same order.
class SlabComm {
 public:
  virtual ~SlabComm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual double max(double value) = 0;
  virtual double sum(double value) = 0;
  // Fills the halo slabs of `window` (layout.window() slabs) from the neighbours' owned slabs;
  // a periodic axis wraps from the last rank to the first. Non-periodic outer halos are untouched.
  virtual void exchange(double* window, const SlabLayout& layout) = 0;
  // Rank `root`'s bytes on every rank (resized).
  virtual void broadcast(std::vector<unsigned char>& bytes, int root) = 0;
  // Sends `bytes` to rank + 1 and returns what rank - 1 sent (empty on rank 0; the last rank
  // sends nothing): the one neighbour slab a whole-grid difference needs, no wrap.
  virtual std::vector<unsigned char> shift_right(const std::vector<unsigned char>& bytes) = 0;
  // A relay in rank order (a streaming checksum over slabs): rank r > 0 receives `bytes` from
  // rank r - 1 (receive_left), updates them, and rank r < size - 1 passes them on (send_right).
  virtual void receive_left(std::vector<unsigned char>& bytes) = 0;
  virtual void send_right(const std::vector<unsigned char>& bytes) = 0;
};

// The lowest of the ranks' node indices (`none` where a rank has none): every rank gets it, so a
// refusal is collective and no rank waits in a later reduction for one that threw.
inline std::size_t lowest_node(SlabComm& comm, std::size_t mine, std::size_t none) {
  if (comm.sum(mine == none ? 0.0 : 1.0) == 0.0) return none;
  return static_cast<std::size_t>(-comm.max(-static_cast<double>(mine)));
}

class SerialSlabComm final : public SlabComm {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  double max(double value) override { return value; }
  double sum(double value) override { return value; }
  void exchange(double* window, const SlabLayout& layout) override;
  void broadcast(std::vector<unsigned char>&, int) override {}
  std::vector<unsigned char> shift_right(const std::vector<unsigned char>&) override { return {}; }
  void receive_left(std::vector<unsigned char>&) override {}
  void send_right(const std::vector<unsigned char>&) override {}
};

}  // namespace hjtab::hjb
