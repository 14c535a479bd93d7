// SPDX-License-Identifier: Apache-2.0
#pragma once
// Heap allocations counted so far by the calling thread (see counting_allocator.cpp). Only binaries
// built with hk_add_allocation_test() have it.

namespace hk::test {

long heap_allocations();

}  // namespace hk::test
