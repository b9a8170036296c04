// KBC_ADDRESS_SANITIZER: 1 when this translation unit is built under AddressSanitizer (GCC's
// __SANITIZE_ADDRESS__ or clang's __has_feature), else 0. Code that takes memory from somewhere other
// than malloc and operator new (alloc_counter.cpp, series_memory.cpp) leaves it to ASan then.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define KBC_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define KBC_ADDRESS_SANITIZER 1
#endif
#endif
#ifndef KBC_ADDRESS_SANITIZER
#define KBC_ADDRESS_SANITIZER 0
#endif
