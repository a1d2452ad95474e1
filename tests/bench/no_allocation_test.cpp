// No heap allocation inside a step (design.md: "Stepping is the hot path: no allocation and no
// exceptions inside it"). The allocators are replaced by counting versions; a rollout
// without a trace must allocate nothing per control step. Setup a rollout does once (a
// rigid-body world of its own) may allocate, so for every fidelity the test compares a rollout
// of N steps with one of 4 N steps from the same start and seed: the extra 3 N steps must add no
// allocation. The kinematic models must not allocate at all.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "foresight/model/scene.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/sim/make_simulator.hpp"

// Counting replacements of the C allocator (glibc allows a program to replace malloc, free,
// calloc, realloc and the aligned variants, and exports its own as __libc_*), so that allocations
// made by C code and by Bullet's btAlignedAlloc (which calls malloc) are counted too; and of
// global operator new/delete, routed through them.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<long> g_allocations{0};
void count() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t align, std::size_t n) {
  count();
  return __libc_memalign(align, n);
}
void* aligned_alloc(std::size_t align, std::size_t n) {
  count();
  return __libc_memalign(align, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) {
  count();
  void* p = __libc_memalign(align, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}

namespace {
void* new_or_throw(std::size_t n) {
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* aligned_new_or_throw(std::size_t n, std::align_val_t a) {
  if (void* p = __libc_memalign(static_cast<std::size_t>(a), n == 0 ? 1 : n)) {
    count();
    return p;
  }
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return new_or_throw(n); }
void* operator new[](std::size_t n) { return new_or_throw(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new(std::size_t n, std::align_val_t a) { return aligned_new_or_throw(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return aligned_new_or_throw(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace foresight {
namespace {

/// Allocations made by one rollout of `steps` control steps without a trace.
long allocations_of_rollout(const Simulator& sim, std::int64_t steps) {
  const Pose2 start{0.2, -0.2, M_PI / 4};  // the repeats' start: it meets the wall within 5 s
  const long before = g_allocations.load();
  const Pose2 end = sim.rollout(start, steps, 7, 3, nullptr);
  const long after = g_allocations.load();
  EXPECT_TRUE(std::isfinite(end.x_m));
  return after - before;
}

/// The shipped scene at `fidelity`, with a stand-in ray model when the shipped calibration has
/// none (its values do not matter for counting allocations).
Scene scene_at(const std::string& fidelity) {
  Scene s = load_scene(SceneFiles{});
  s.fidelity = fidelity_preset(fidelity);
  if (!s.calibration.has_ir_ray) {
    s.calibration.has_ir_ray = true;
    s.calibration.ir_ray.reflectance["grey_panel"] = 0.5;
  }
  return s;
}

TEST(NoAllocation, CountingAllocatorSeesAllocations) {
  // The test would be worthless if the replaced allocators were not the ones called.
  long before = g_allocations.load();
  auto* v = new std::vector<int>(1000);
  EXPECT_GE(g_allocations.load() - before, 2);
  delete v;
  before = g_allocations.load();
  void* volatile p = std::malloc(64);  // volatile: the call must happen
  EXPECT_EQ(g_allocations.load() - before, 1);
  std::free(p);
}

TEST(NoAllocation, MinimalRolloutAllocatesNothing) {
  const Scene scene = scene_at("minimal");
  const auto sim = make_simulator(scene);
  allocations_of_rollout(*sim, 10);  // warm-up: any lazily built static state
  EXPECT_EQ(allocations_of_rollout(*sim, 2000), 0);
}

TEST(NoAllocation, RaycastRolloutAllocatesNothing) {
  const Scene scene = scene_at("raycast");
  const auto sim = make_simulator(scene);
  allocations_of_rollout(*sim, 10);
  EXPECT_EQ(allocations_of_rollout(*sim, 2000), 0);
}

TEST(NoAllocation, DynamicStepsAllocateNothing) {
  const Scene scene = scene_at("dynamic");
  const auto sim = make_simulator(scene);
  allocations_of_rollout(*sim, 10);
  // 300 steps (3 s) and 1200 steps (12 s, many wall contacts): the same per-rollout setup.
  const long short_run = allocations_of_rollout(*sim, 300);
  const long long_run = allocations_of_rollout(*sim, 1200);
  RecordProperty("setup_allocations", int(short_run));
  EXPECT_EQ(long_run, short_run) << "steps 300..1200 of a dynamic rollout allocated";
}

/// Allocations made by eight swarm rollouts side by side (lanes) and one alone, of `steps`
/// control steps: five robots close together (they see and push each other) and a replayed one.
long allocations_of_swarm(const Simulator& sim, std::int64_t steps) {
  SwarmStart swarm;
  for (int j = 0; j < 5; ++j)
    swarm.robots.emplace_back(Pose2{0.09 * std::cos(1.2 * j), 0.09 * std::sin(1.2 * j), 2.0 * j});
  swarm.replayed.push_back({{{0.25, 0.0, 0.0}, {0.2, 0.05, 0.0}}});
  std::vector<Pose2> out(9 * 5);
  const long before = g_allocations.load();
  sim.swarm_rollouts(swarm, steps, 7, 3, 9, out.data());
  const long after = g_allocations.load();
  EXPECT_TRUE(std::isfinite(out.back().x_m));
  return after - before;
}

// A swarm's rollouts allocate while they set up (each robot's lanes) and not in their steps.
TEST(NoAllocation, KinematicSwarmStepsAllocateNothing) {
  for (const char* fidelity : {"minimal", "raycast"}) {
    const auto sim = make_simulator(scene_at(fidelity));
    allocations_of_swarm(*sim, 10);
    EXPECT_EQ(allocations_of_swarm(*sim, 1200), allocations_of_swarm(*sim, 300)) << fidelity;
  }
}

}  // namespace
}  // namespace foresight
