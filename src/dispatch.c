/*
 * dispatch.c - choose the kernels for the CPU (BLAKE3-style dispatcher).
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * The choice is returned to the frame and kept there; nothing global is
 * written, so render threads share no mutable state.  AUTO takes the widest
 * ISA the CPU has, unless the environment variable FLIPAA_ISA names one
 * (flipaa_isa_name: "scalar", "sse2", "sse41"), which is how tests force
 * the reference.
 */
#include "flipaa_impl.h"

#include <stdlib.h>

static const fa_kernels kernels_scalar = {
	FLIPAA_ISA_SCALAR, fa_gradients_scalar, fa_resolve_scalar
};
#ifdef FLIPAA_HAVE_X86
static const fa_kernels kernels_sse2 = {
	FLIPAA_ISA_SSE2, fa_gradients_sse2, fa_resolve_sse2
};
static const fa_kernels kernels_sse41 = {
	FLIPAA_ISA_SSE41, fa_gradients_sse41, fa_resolve_sse41
};
#endif

static int cpu_has(flipaa_isa isa)
{
#ifdef FLIPAA_HAVE_X86
	if (isa == FLIPAA_ISA_SSE2)
		return __builtin_cpu_supports("sse2");
	if (isa == FLIPAA_ISA_SSE41)
		return __builtin_cpu_supports("sse4.1");
#endif
	return isa == FLIPAA_ISA_SCALAR;
}

static const fa_kernels *kernels_for(flipaa_isa isa)
{
	if (!cpu_has(isa))
		return NULL;
	switch (isa) {
#ifdef FLIPAA_HAVE_X86
	case FLIPAA_ISA_SSE2:  return &kernels_sse2;
	case FLIPAA_ISA_SSE41: return &kernels_sse41;
#endif
	case FLIPAA_ISA_SCALAR: return &kernels_scalar;
	default: return NULL;
	}
}

const fa_kernels *fa_select_kernels(flipaa_isa want)
{
	if (want == FLIPAA_ISA_AUTO) {
		const char *env = getenv("FLIPAA_ISA");
		flipaa_isa forced;
		/* an unknown value (and "auto") falls through to the CPU's best */
		if (env && flipaa_isa_from_name(env, &forced) == FLIPAA_OK && forced != FLIPAA_ISA_AUTO)
			return kernels_for(forced);
		if (cpu_has(FLIPAA_ISA_SSE41)) return kernels_for(FLIPAA_ISA_SSE41);
		if (cpu_has(FLIPAA_ISA_SSE2))  return kernels_for(FLIPAA_ISA_SSE2);
		return &kernels_scalar;
	}
	return kernels_for(want);
}
