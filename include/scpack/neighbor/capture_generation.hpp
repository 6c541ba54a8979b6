#pragma once
// The number a backend keys its captured launches by (Backend::run_steps: the Thrust backend
// on CUDA replays a CUDA graph captured for the same number). A graph holds the kernels'
// arguments, the pointers into one Verlet list's and one minimiser's arrays among them, and
// copies of one backend share their graph cache. So no two lists of the process may ever show
// the same number: not two Minimizers on copies of one backend, and not a list and its copy
// (the copy has arrays of its own). Every value comes from one process-wide counter, and a
// copy takes a fresh one.

#include <atomic>
#include <cstdint>

namespace scpack::neighbor
{

class CaptureGeneration
{
  public:
    CaptureGeneration() : value_(next()) {}
    CaptureGeneration(CaptureGeneration const&) : value_(next()) {}
    CaptureGeneration& operator=(CaptureGeneration const&)
    {
        value_ = next();
        return *this;
    }

    // after any change a captured launch would not see: buffers, grid, box, build options
    void advance() { value_ = next(); }
    std::uint64_t value() const { return value_; }

  private:
    static std::uint64_t next()
    {
        static std::atomic<std::uint64_t> counter{0};
        return counter.fetch_add(1, std::memory_order_relaxed);
    }
    std::uint64_t value_;
};

} // namespace scpack::neighbor
