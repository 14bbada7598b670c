#pragma once
// Hot loops of the reference model are compiled twice — for the x86-64 baseline and for
// AVX2 — and the loader picks the variant the CPU supports (GCC function multiversioning).
// The arithmetic is the same integer-exact code in both, so results do not depend on it.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(UWME_NO_MULTIVERSION)
#define UWME_MULTIVERSION __attribute__((target_clones("avx2", "default")))
#define UWME_HAVE_AVX2_DISPATCH 1
#else
#define UWME_MULTIVERSION
#define UWME_HAVE_AVX2_DISPATCH 0
#endif
