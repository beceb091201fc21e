#pragma once
// GRASPSIM_UNDER_ASAN / GRASPSIM_SANITIZED: 1 when this file is compiled with AddressSanitizer /
// with ASan or ThreadSanitizer, whichever compiler says so (g++: __SANITIZE_ADDRESS__ and
// __SANITIZE_THREAD__; clang: __has_feature). Sanitizers reserve terabytes of shadow address
// space, so code limiting the address space, and its tests, must know.

#if defined(__SANITIZE_ADDRESS__)
#define GRASPSIM_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GRASPSIM_UNDER_ASAN 1
#endif
#endif
#ifndef GRASPSIM_UNDER_ASAN
#define GRASPSIM_UNDER_ASAN 0
#endif

#if defined(__SANITIZE_THREAD__)
#define GRASPSIM_UNDER_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define GRASPSIM_UNDER_TSAN 1
#endif
#endif
#ifndef GRASPSIM_UNDER_TSAN
#define GRASPSIM_UNDER_TSAN 0
#endif

#define GRASPSIM_SANITIZED (GRASPSIM_UNDER_ASAN || GRASPSIM_UNDER_TSAN)
