#pragma once
// Turns floating-point contraction off for the rest of the translation unit. Included first,
// before any other header, by the environment sources whose numbers are compared bit for bit:
// the MPE world against numpy, which rounds every operation separately, and the football engine
// and the generator's draws against recorded replays. Fused multiply-adds (-march=native on FMA
// CPUs with GCC's default -ffp-contract=fast) would round differently; being first, the pragma
// also covers the inline functions of the headers that follow.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif
