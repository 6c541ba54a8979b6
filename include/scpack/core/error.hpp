#pragma once
// Errors: device code reports through flag bits, the host decides and throws scpack::Error.

#include <stdexcept>
#include <string>

namespace scpack
{

class Error : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

// Bits of the device-side status word (neighbor/verlet_list.hpp).
enum ErrorFlags : int
{
    REBUILD_NEEDED = 1 << 0,     // some rod moved more than half the skin
    CELL_OVERFLOW = 1 << 1,      // a cell held more rods than its capacity
    NEIGHBOR_OVERFLOW = 1 << 2,  // a rod had more neighbours than the list capacity
};

#define SCPACK_REQUIRE(cond, msg)                                                                  \
    do                                                                                             \
    {                                                                                              \
        if (!(cond))                                                                               \
            throw ::scpack::Error(std::string(msg));                                               \
    } while (0)

} // namespace scpack
