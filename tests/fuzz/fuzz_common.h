/*
 * fuzz_common.h - helpers shared by the libFuzzer targets.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * Each target defines LLVMFuzzerTestOneInput().  It is linked either with
 * libFuzzer (clang -fsanitize=fuzzer, `make fuzz`) or with replay.c, a tiny
 * main() that feeds it every file of the stored corpus (`make check`).
 * A violated invariant prints what and where, then aborts, which both
 * libFuzzer and the test driver report as a failure.
 */
#ifndef FLIPAA_FUZZ_COMMON_H
#define FLIPAA_FUZZ_COMMON_H

/* the targets check the pattern helpers too */
#define FLIPAA_EXPERIMENTAL_API 1
#include "flipaa.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FZ_CHECK(cond) do { \
	if (!(cond)) { \
		fprintf(stderr, "%s:%d: invariant violated: %s\n", __FILE__, __LINE__, #cond); \
		abort(); \
	} \
} while (0)

#define FZ_CHECK_STATUS(got, want) do { \
	flipaa_status fz_g = (got), fz_w = (want); \
	if (fz_g != fz_w) { \
		fprintf(stderr, "%s:%d: %s returned %d (%s), expected %d (%s)\n", __FILE__, __LINE__, \
		        #got, (int)fz_g, flipaa_status_string(fz_g), (int)fz_w, flipaa_status_string(fz_w)); \
		abort(); \
	} \
} while (0)

/* every status a function may return is one of the documented values */
static inline int fz_status_known(flipaa_status s)
{
	return (int)s >= FLIPAA_OK && (int)s <= FLIPAA_ERROR_ISA;
}

/* Input reader: past the end every read gives 0, so any input is valid. */
typedef struct fz_in {
	const uint8_t *p;
	size_t n, off;
} fz_in;

static inline uint8_t fz_u8(fz_in *in)
{
	return in->off < in->n ? in->p[in->off++] : 0;
}

static inline uint16_t fz_u16(fz_in *in)
{
	uint16_t a = fz_u8(in);
	return (uint16_t)(a | (uint16_t)fz_u8(in) << 8);
}

static inline uint32_t fz_u32(fz_in *in)
{
	uint32_t a = fz_u16(in);
	return a | (uint32_t)fz_u16(in) << 16;
}

static inline float fz_f32_bits(fz_in *in)
{
	uint32_t u = fz_u32(in);
	float f;
	memcpy(&f, &u, sizeof f);
	return f;
}

static inline double fz_f64_bits(fz_in *in)
{
	uint64_t u = fz_u32(in);
	double d;
	u |= (uint64_t)fz_u32(in) << 32;
	memcpy(&d, &u, sizeof d);
	return d;
}

/* A config double: mostly values around the documented limits, sometimes
 * raw bits (NaN, Inf, denormals, anything). */
static inline double fz_param(fz_in *in, double keep)
{
	static const double table[] = {
		0.0, -0.0, 1e-300, 4.9e-324, 0.05, 0.0999999, 0.1, 0.25, 0.5, 1.0, 2.0, 2.5,
		3.999999, 4.0, 4.0000001, 9.99, 10.0, 10.0001, 999.0, 1000.0, 1000.0001,
		-1.0, -1e-300, 1e300, 0.01, 0.3, 0.02352941
	};
	uint8_t b = fz_u8(in);
	if (b < 128)
		return keep;
	if (b < 128 + 64)
		return table[(b - 128) % (sizeof table / sizeof table[0])];
	if (b < 250)
		return (double)fz_u16(in) / 4096.0;
	if (b == 250) return NAN;
	if (b == 251) return INFINITY;
	if (b == 252) return -INFINITY;
	return fz_f64_bits(in);
}

/* A small enum value that is usually valid but can be anything. */
static inline int fz_enum(fz_in *in, int count, int keep)
{
	uint8_t b = fz_u8(in);
	if (b < 128)
		return keep;
	if (b < 240)
		return b % count;
	if (b < 250)
		return count + (b - 240);   /* just out of range */
	if (b == 250) return -1;
	return (int)fz_u32(in);
}

/* While a reported bug is open, FLIPAA_FUZZ_SKIP=name[,name] turns its check
 * off so fuzzing can go on looking for others (never set in make check). */
static inline int fz_skip(const char *name)
{
	const char *e = getenv("FLIPAA_FUZZ_SKIP");
	size_t n = strlen(name);
	while (e && *e) {
		if (strncmp(e, name, n) == 0 && (e[n] == 0 || e[n] == ','))
			return 1;
		e = strchr(e, ',');
		if (e)
			e++;
	}
	return 0;
}

#endif /* FLIPAA_FUZZ_COMMON_H */
