// After construction the step allocates nothing (STYLE.md 2). Two counters see every heap
// allocation of this binary: a replaced operator new (std containers, strings), and malloc & co.,
// wrapped at link time (--wrap) for this test's and hk_controller's objects, where Eigen's
// inlined allocations land.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "controller/test_matrices.hpp"
#include "hk/controller/homeokinetic_controller.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void* __real_aligned_alloc(std::size_t alignment, std::size_t size);
int __real_posix_memalign(void** p, std::size_t alignment, std::size_t size);

void* __wrap_malloc(std::size_t size) {
  ++g_allocations;
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t count, std::size_t size) {
  ++g_allocations;
  return __real_calloc(count, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  ++g_allocations;
  return __real_realloc(p, size);
}
void* __wrap_aligned_alloc(std::size_t alignment, std::size_t size) {
  ++g_allocations;
  return __real_aligned_alloc(alignment, size);
}
int __wrap_posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  ++g_allocations;
  return __real_posix_memalign(p, alignment, size);
}
}

// These replacements pair operator new with free() on purpose; GCC's check cannot see that.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = __real_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return __real_malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  ++g_allocations;
  void* p = nullptr;
  if (__real_posix_memalign(&p, static_cast<std::size_t>(alignment), size == 0 ? 1 : size) == 0) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return operator new(size, alignment);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

TEST_CASE("TheCountersSeeAllocations", "[allocation]") {
  // Construction preallocates about twenty Eigen buffers: the counters must see them.
  long before = g_allocations;
  hk::controller::HomeokineticController controller(3, 2);
  CHECK(g_allocations - before >= 20);
  CHECK(controller.motors() == 2);
  before = g_allocations;
  std::vector<int> v(3);
  CHECK(g_allocations - before == 1);
  CHECK(v.size() == 3);
}

TEST_CASE("StepDoesNotAllocate", "[allocation]") {
  struct Shape {
    int n;
    int m;
  };
  const Shape shape = GENERATE(Shape{2, 2}, Shape{6, 3}, Shape{20, 20}, Shape{100, 100});
  INFO("n = " << shape.n << ", m = " << shape.m);
  hk::controller::HomeokineticController controller(shape.n, shape.m,
                                                    hk::test::safeguarded_params());
  std::mt19937_64 rng(4);
  std::vector<Eigen::VectorXd> inputs;
  for (int t = 0; t < 20; ++t) inputs.push_back(hk::test::uniform_vector(shape.n, 1.0, rng));
  Eigen::VectorXd y(shape.m);
  const Eigen::VectorXd bad = Eigen::VectorXd::Constant(shape.n, std::nan(""));

  const long before = g_allocations;
  for (const auto& x : inputs) controller.step(x, y);
  controller.step(bad, y);
  const long during = g_allocations - before;

  CHECK(during == 0);
  CHECK(controller.state().step == 20);
  CHECK(controller.last_report().learned_controller);  // the counted steps did learn
}
