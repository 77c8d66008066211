/*
 * kernels_sse41.c - SSE4.1 twins of kernels_scalar.c (bit-identical).
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * The same code as kernels_sse2.c with SSE4.1's unsigned 32-bit max in
 * place of the SSE2 emulation; compiled with -msse4.1 only.
 */
#include <smmintrin.h>

#define FA_HAVE_SSE41 1
#define FA_SSE_SUFFIX(name) name##_sse41
#include "kernels_sse2.c"
