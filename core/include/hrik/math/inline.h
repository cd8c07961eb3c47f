#pragma once
// HRIK_INLINE: inlined at every call. For the small functions of the
// closed forms' inner loops (sin/cos, atan2, a rotated vector), whose calls
// cost as much as their bodies; it keeps the hot path's code independent of
// which translation unit's copy of a template the linker happens to keep.
#if defined(__GNUC__)
#define HRIK_INLINE inline __attribute__((always_inline))
#else
#define HRIK_INLINE inline
#endif
