// The memory a process can have, asked before the large allocations (a sample, a tiling), so that
// what the machine cannot hold is refused with its size instead of a bare std::bad_alloc.
#pragma once

#include <string>

namespace ovallab {

// the memory this machine can give a process now (bytes; 0 when it cannot tell)
double available_memory_bytes();

// "3.2 GB"
std::string gigabytes(double bytes);

// throws ovallab::Error "<what>: about <need> needed; this machine has <have> available: <fix>"
// when need is more than the machine has now (nothing when it cannot tell)
void check_memory(double need_bytes, const std::string& what, const std::string& fix);

}  // namespace ovallab
