/*
 * flipaa_impl.h - private declarations shared by the library's files.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#ifndef FLIPAA_IMPL_H
#define FLIPAA_IMPL_H

#include "flipaa.h"

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

/* Fixed-point scale of encoded channels: 0..1 becomes 0..FA_ENC_ONE. */
#define FA_ENC_ONE 65535u

/* LUMA metric weights in 1/256 (Rec. 709 0.2126, 0.7152, 0.0722). */
#define FA_LUMA_R 54
#define FA_LUMA_G 183
#define FA_LUMA_B 19
#define FA_LUMA_ONE 256

/* One primary sample in a store (FLIPAA_SAMPLE_BYTES bytes). */
typedef struct fa_sample {
	float c[5];      /* linear r, g, b, filter, transmit */
	uint16_t e[4];   /* encoded r, g, b, transmit (0 when transmit is unused) */
	uint8_t bad;     /* nonzero: some channel was NaN or infinite */
	uint8_t pad[3];
} fa_sample;
_Static_assert(sizeof(fa_sample) == FLIPAA_SAMPLE_BYTES, "flipaa.h promises this record size");

/* Sample classes: samples on horizontal pixel edges (H), on vertical pixel
 * edges (V) and on 2x2 block centres (C, FLIPTRI only).  A sample is named by
 * (class, line, pos):
 *   FLIPTRI  H: line k = edge row y = 2k,  pos = pixel column i
 *            V: line k = edge col x = 2k,  pos = pixel row j
 *            C: line b, pos a: the centre of the 2x2 block (2a.., 2b..)
 *   FLIPQUAD H: line = edge row y (0..H),   pos = pixel column
 *            V: line = edge col x (0..W),   pos = pixel row                 */
enum { FA_CLASS_H = 0, FA_CLASS_V = 1, FA_CLASS_C = 2, FA_CLASSES = 3 };

typedef struct fa_class_range {
	int line0, nlines;   /* lines line0 .. line0 + nlines - 1 */
	int pos0, npos;      /* positions pos0 .. pos0 + npos - 1 */
	size_t base;         /* index of (line0, pos0) in the store */
} fa_class_range;

/* The primary samples needed by the pixels of one rectangle. */
typedef struct fa_store {
	fa_class_range cls[FA_CLASSES];
	size_t count;
	fa_sample *s;
} fa_store;

typedef struct fa_ref {
	int cls, line, pos;
} fa_ref;

/* ---- patterns.c ---------------------------------------------------------- */
int fa_pixel_refs(flipaa_primary primary, int i, int j, fa_ref refs[4]);
void fa_sample_position(flipaa_primary primary, const fa_ref *r, double *x, double *y);
void fa_store_ranges(flipaa_primary primary, const flipaa_rect *pix, fa_store *st);
static inline size_t fa_store_index(const fa_store *st, const fa_ref *r)
{
	const fa_class_range *c = &st->cls[r->cls];
	return c->base + (size_t)(r->line - c->line0) * (size_t)c->npos + (size_t)(r->pos - c->pos0);
}
/* The pixel of `win` that owns a sample in frame mode. */
void fa_sample_owner(flipaa_primary primary, const flipaa_rect *win, const fa_ref *r, int *ox, int *oy);
/* Refinement points for pixel (i, j), mirrored by parity; stratum is the
 * side of one jitter cell.  Returns 0, 4 or 16. */
int fa_refine_points(flipaa_refine refine, int i, int j, double *u, double *v, double *stratum);
/* Deterministic hash of a refinement sample, in [0, 1). */
double fa_jitter_hash(int i, int j, int level, int s, int axis);

/* The gradient between two encoded colours (r, g, b, t) in integer units:
 * the specification every kernel follows. */
static inline uint32_t fa_metric_diff(flipaa_metric m, const uint16_t a[4], const uint16_t b[4])
{
	int32_t d0 = (int32_t)a[0] - b[0], d1 = (int32_t)a[1] - b[1];
	int32_t d2 = (int32_t)a[2] - b[2], d3 = (int32_t)a[3] - b[3];
	uint32_t a0 = (uint32_t)(d0 < 0 ? -d0 : d0), a1 = (uint32_t)(d1 < 0 ? -d1 : d1);
	uint32_t a2 = (uint32_t)(d2 < 0 ? -d2 : d2), a3 = (uint32_t)(d3 < 0 ? -d3 : d3);
	if (m == FLIPAA_METRIC_SUM)
		return a0 + a1 + a2 + a3;
	if (m == FLIPAA_METRIC_MAX) {
		uint32_t v = a0 > a1 ? a0 : a1;
		v = v > a2 ? v : a2;
		return v > a3 ? v : a3;
	} else {
		int32_t l = FA_LUMA_R * d0 + FA_LUMA_G * d1 + FA_LUMA_B * d2;
		return (uint32_t)(l < 0 ? -l : l) + FA_LUMA_ONE * a3;
	}
}

/* ---- per-ISA kernels --------------------------------------------------- */
/* Gradient job for n pixels with k primary samples each: encoded channel ch
 * of slot s of pixel p is e[(s * 4 + ch) * stride + p]. */
typedef struct fa_grad_job {
	int n, k, stride;
	flipaa_metric metric;
	const uint16_t *e;
	uint32_t *gmax;   /* [n] largest pair-wise gradient */
	uint32_t *gsum;   /* [n] sum of the pair-wise gradients */
} fa_grad_job;

/* Resolve job: out[p * 5 + ch] = (pw[p] * psum + rsum[ch * stride + p]) / count[p]
 * with psum = ((c[s0] + c[s1]) + c[s2]) (+ c[s3]) where channel ch of slot s
 * of pixel p is c[(s * 5 + ch) * stride + p]; count 0 gives 0. */
typedef struct fa_resolve_job {
	int n, k, stride;
	const float *c;
	const float *rsum;
	const float *count;
	const float *pw;
	float *out;
	size_t out_pixel_stride; /* floats between pixels of out (5) */
} fa_resolve_job;

typedef struct fa_kernels {
	flipaa_isa isa;
	void (*gradients)(const fa_grad_job *job);
	void (*resolve)(const fa_resolve_job *job);
} fa_kernels;

void fa_gradients_scalar(const fa_grad_job *job);
void fa_resolve_scalar(const fa_resolve_job *job);
#ifdef FLIPAA_HAVE_X86
void fa_gradients_sse2(const fa_grad_job *job);
void fa_resolve_sse2(const fa_resolve_job *job);
void fa_gradients_sse41(const fa_grad_job *job);
void fa_resolve_sse41(const fa_resolve_job *job);
#endif

/* dispatch.c: the kernels for an ISA request (AUTO honours $FLIPAA_ISA).
 * Returns NULL if the request cannot be met. */
const fa_kernels *fa_select_kernels(flipaa_isa want);

/* ---- per-quadrant escalation (FLIPAA_FLAG_QUADRANTS) -------------------- */
/* A refined pixel's primary samples (slots 0..k-1) and first-level samples
 * (slots k..k+n1-1), paired where they lie within FA_QPAIR_DIST px of each
 * other; mask = the pixel quadrants (bit q, q = right + 2 * lower) the
 * segment between the two crosses.  One layout per pixel parity. */
#define FA_QPAIR_DIST 0.65
#define FA_QSLOTS 20
typedef struct fa_qpair {
	uint8_t a, b, mask;
} fa_qpair;
typedef struct fa_qlayout {
	int npairs;
	fa_qpair pair[FA_QSLOTS * (FA_QSLOTS - 1) / 2];
	uint8_t quad1[16];   /* quadrant of each first-level sample */
	uint8_t quad2[16];   /* quadrant of each escalation sample */
} fa_qlayout;
/* patterns.c: the layout of pixel parity (i & 1, j & 1). */
void fa_quadrant_layout(const flipaa_config *cfg, int i_odd, int j_odd, fa_qlayout *out);

/* ---- the frame --------------------------------------------------------- */
struct flipaa_frame {
	flipaa_config cfg;
	int width, height;
	flipaa_rect win;
	const fa_kernels *k;
	double unit;              /* integer gradient units per metric unit */
	float inv_gamma;

	fa_store store;           /* FRAME mode only */
	int presample_done;
	int threshold_known;
	double threshold;         /* metric units */
	uint64_t ti;              /* refine when gradient > ti */
	uint64_t te;              /* escalate when range > te */
	double prev_mean;
	int have_prev;
	fa_qlayout quad[4];       /* FLIPAA_FLAG_QUADRANTS: by parity i&1 | (j&1)<<1 */

	atomic_uint_fast64_t grad_sum;   /* exact: integer gradient units */
	atomic_uint_fast64_t grad_count;
};

void *fa_alloc(const flipaa_config *cfg, size_t size);
void fa_free(const flipaa_config *cfg, void *p);

#endif /* FLIPAA_IMPL_H */
