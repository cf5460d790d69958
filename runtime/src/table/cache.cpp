// Decoded-tile caches: the table's shared one (behind a priority-inheritance mutex) and
// per-thread handles.
#include <pthread.h>

#include <cstdlib>

#include "codec/codec_table.h"
#include "table/table_internal.h"

namespace hjtab::runtime::detail {

namespace {

// Doubles in a cache slot: the largest cached block of any situation (1 without any: a valid,
// unused cache).
std::uint64_t slot_values_of(const hjt_table* t) {
  std::uint64_t v = 1;
  for (std::uint32_t s = 0; s < t->situation_count; ++s)
    if (cached_codec(t->values[s].codec) && t->values[s].block_values > v)
      v = t->values[s].block_values;
  return v;
}

// A mutex a SCHED_FIFO thread may wait on: with priority inheritance the preempted holder runs at
// the waiter's priority until it unlocks, so the waiter sleeps instead of spinning (a spin lock
// livelocks when the holder shares the waiter's core). A plain mutex where PI is unsupported.
bool init_lock(pthread_mutex_t* m) {
  pthread_mutexattr_t a;
  if (pthread_mutexattr_init(&a) != 0) return false;
  const bool pi = pthread_mutexattr_setprotocol(&a, PTHREAD_PRIO_INHERIT) == 0 &&
                  pthread_mutex_init(m, &a) == 0;
  pthread_mutexattr_destroy(&a);
  return pi || pthread_mutex_init(m, nullptr) == 0;
}

}  // namespace

std::uint32_t shared_cache_slots(const hjt_table* t) {
  const std::uint64_t n = kSharedCacheBytes / (slot_values_of(t) * sizeof(double));
  return n > HJT_DEFAULT_CACHE_SLOTS ? static_cast<std::uint32_t>(n) : HJT_DEFAULT_CACHE_SLOTS;
}

hjt_cache* cache_create(const hjt_table* t, std::uint32_t slots) {
  if (!t || slots == 0) return nullptr;
  const std::uint64_t slot_values = slot_values_of(t);
  auto* c = static_cast<hjt_cache*>(std::calloc(1, sizeof(hjt_cache)));
  if (!c) return nullptr;
  if (!init_lock(&c->lock)) {
    std::free(c);
    return nullptr;
  }
  c->table = t;
  c->slots = slots;
  c->slot_values = slot_values;
  c->data = static_cast<double*>(std::malloc(slots * slot_values * sizeof(double)));
  c->keys = static_cast<std::uint64_t*>(std::calloc(slots, sizeof(std::uint64_t)));
  c->stamps = static_cast<std::uint64_t*>(std::calloc(slots, sizeof(std::uint64_t)));
  c->tile_base =
      static_cast<std::uint64_t*>(std::malloc((t->situation_count + 1) * sizeof(std::uint64_t)));
  std::uint64_t tiles = 0;
  if (c->tile_base)
    for (std::uint32_t s = 0; s <= t->situation_count; ++s) {
      c->tile_base[s] = tiles;
      if (s < t->situation_count && cached_codec(t->values[s].codec))
        tiles += t->values[s].block_count;
    }
  c->slot_of = static_cast<std::uint32_t*>(std::calloc(tiles ? tiles : 1, sizeof(std::uint32_t)));
  bool zfp = false;
  for (std::uint32_t s = 0; s < t->situation_count; ++s)
    zfp = zfp || (kRuntimeZfp && t->values[s].codec == HJT_CODEC_ZFP);
  if (zfp) c->zfp = zfp_context_create(t);
  if (!c->data || !c->keys || !c->stamps || !c->tile_base || !c->slot_of || (zfp && !c->zfp)) {
    cache_destroy(c);
    return nullptr;
  }
  return c;
}

void cache_destroy(hjt_cache* c) {
  if (!c) return;
  std::free(c->data);
  std::free(c->keys);
  std::free(c->stamps);
  std::free(c->tile_base);
  std::free(c->slot_of);
  zfp_context_destroy(c->zfp);
  pthread_mutex_destroy(&c->lock);
  std::free(c);
}

}  // namespace hjtab::runtime::detail

extern "C" {

hjt_cache* hjt_cache_create(const hjt_table* table, uint32_t slots) {
  return hjtab::runtime::detail::cache_create(table, slots);
}

void hjt_cache_destroy(hjt_cache* cache) { hjtab::runtime::detail::cache_destroy(cache); }

void hjt_cache_stats(const hjt_cache* cache, uint64_t* hits, uint64_t* decodes) {
  if (hits) *hits = 0;
  if (decodes) *decodes = 0;
  if (!cache) return;
  // The shared cache's counters move under its lock while other threads query.
  auto* lock = const_cast<pthread_mutex_t*>(&cache->lock);
  pthread_mutex_lock(lock);
  if (hits) *hits = cache->hits;
  if (decodes) *decodes = cache->decodes;
  pthread_mutex_unlock(lock);
}

const hjt_cache* hjt_shared_cache(const hjt_table* table) { return table ? table->cache : nullptr; }

}  // extern "C"
