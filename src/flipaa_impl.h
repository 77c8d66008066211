/*
 * flipaa_impl.h - private declarations shared by the library's files.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#ifndef FLIPAA_IMPL_H
#define FLIPAA_IMPL_H

/* the library implements the experimental API too */
#define FLIPAA_EXPERIMENTAL_API 1
#include "flipaa.h"

#include <math.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* Fixed-point scale of encoded channels: 0..1 becomes 0..FA_ENC_ONE, so a
 * gradient of 1 (gradient units) is FA_ENC_ONE integer units. */
#define FA_ENC_ONE 65535u

/* The colour channels the library carries: r, g, b and transmit.  Filter
 * is not among them: POV-Ray's output never reads it (a pixel's alpha is
 * 1 - transmit), so it is not kept, a pixel's filter is 0, and a traced
 * filter only counts for the sample's non-finite flag (fa_packet_t). */
#define FA_CH 4
enum { FA_CH_TRANSMIT = 3 };

/* A traced sample as the refinement strategies see it: colour, encoding
 * and the non-finite flag. */
typedef struct fa_sample {
	float c[FA_CH];  /* linear r, g, b, transmit */
	uint16_t e[4];   /* encoded r, g, b, transmit (0 when transmit is unused) */
	uint8_t bad;     /* nonzero: some channel was NaN or infinite */
} fa_sample;

/* One primary sample in a store (FLIPAA_SAMPLE_BYTES bytes): its r, g and
 * b only, as traced; its transmit is in the store's transmit array, which
 * exists only once some sample's transmit was not 0 (fa_store_put).  Its
 * encoding is a table look-up away (fa_encode) and costs less to redo than
 * to keep; the flag is the colour's own. */
typedef struct fa_stored {
	float c[3];      /* linear r, g, b */
} fa_stored;
_Static_assert(sizeof(fa_stored) == FLIPAA_SAMPLE_BYTES, "flipaa.h promises this record size");

/* Sample classes: samples on horizontal pixel edges (H), on vertical pixel
 * edges (V) and on 2x2 block centres (C, FLIPTRI only).  A sample is named by
 * (class, line, pos):
 *   FLIPTRI  H: line k = edge row y = 2k,  pos = pixel column i
 *            V: line k = edge col x = 2k,  pos = pixel row j
 *            C: line b, pos a: the centre of the 2x2 block (2a.., 2b..)
 *   FLIPQUAD H: line = edge row y (0..H),   pos = pixel column
 *            V: line = edge col x (0..W),   pos = pixel row
 *   CORNERS  H: line = edge row y (0..H),   pos = edge col x (0..W): the
 *               corner where they cross (pixel (x, y)'s upper left)        */
enum { FA_CLASS_H = 0, FA_CLASS_V = 1, FA_CLASS_C = 2, FA_CLASSES = 3 };

typedef struct fa_class_range {
	int line0, nlines;   /* lines line0 .. line0 + nlines - 1 */
	int pos0, npos;      /* positions pos0 .. pos0 + npos - 1 */
	size_t base;         /* index of (line0, pos0) in the store */
	/* index steps of one line and one position: every class is kept in
	 * image rows (a V line is an image column, so V steps by line 1), so
	 * the samples of a row of pixels are next to each other in memory */
	size_t line_step, pos_step;
} fa_class_range;

/* The primary samples needed by the pixels of one rectangle. */
/* First-hit signals of one primary sample (FLIPAA_SIGNAL_BYTES bytes), kept
 * beside the store, only when the frame's flags ask (signals.c). */
typedef struct fa_aux {
	uint32_t object;   /* object id, 0 = no hit */
	float texture;     /* pigment intensity at the hit, <= 0 = none */
} fa_aux;
_Static_assert(sizeof(fa_aux) == FLIPAA_SIGNAL_BYTES, "flipaa.h promises this record size");

typedef struct fa_store {
	fa_class_range cls[FA_CLASSES];
	size_t count;
	fa_stored *s;
	/* [count] transmits (FLIPAA_TRANSMIT_BYTES each); NULL while every
	 * sample's is 0, which is what most scenes without +UA trace, so they
	 * keep 12 bytes a sample.  Set once (fa_store_put), by whichever
	 * presample tile meets the first transmit that is not 0. */
	float *_Atomic t;
	fa_aux *aux;       /* [count], NULL unless FLIPAA_FLAGS_SIGNALS */
	/* set (to 1, never back) when a sample that is not finite is stored:
	 * while 0, which is nearly always, the readers of the hottest loops
	 * skip the test of every sample (fa_store_all_finite) */
	_Atomic int nonfinite;
} fa_store;

/* The transmit array, NULL while every transmit is 0.  The passes of a
 * frame are ordered by their caller, so a plain load sees what the
 * presample pass set. */
static inline const float *fa_store_tarray(const fa_store *st)
{
	return atomic_load_explicit((float *_Atomic *)&st->t, memory_order_relaxed);
}
/* Every sample stored so far is finite.  Read once per row or call, after
 * the pass that stored them (ordered by the caller, as fa_store_tarray). */
static inline int fa_store_all_finite(const fa_store *st)
{
	return !atomic_load_explicit((_Atomic int *)&st->nonfinite, memory_order_relaxed);
}
static inline void fa_store_saw_nonfinite(fa_store *st)
{
	atomic_store_explicit(&st->nonfinite, 1, memory_order_relaxed);
}
/* Transmit i of a transmit array ta (fa_store_tarray, taken once per row
 * or call: an atomic load is not merged by the compiler). */
static inline float fa_t_at(const float *ta, size_t i)
{
	return ta ? ta[i] : 0.0f;
}
/* The transmit of store sample i. */
static inline float fa_store_t(const fa_store *st, size_t i)
{
	return fa_t_at(fa_store_tarray(st), i);
}

typedef struct fa_ref {
	int cls, line, pos;
} fa_ref;

/* ---- patterns.c ---------------------------------------------------------- */
/* The primary samples of pixel (i, j), the pattern's one definition of
 * which samples a pixel has (patterns.c draws them); inline because every
 * stage walks it per pixel.  Returns k, 3 (FLIPTRI) or 4 (FLIPQUAD,
 * CORNERS). */
static inline int fa_pixel_refs(flipaa_primary primary, int i, int j, fa_ref refs[4])
{
	if (primary == FLIPAA_PRIMARY_FLIPTRI) {
		refs[0].cls = FA_CLASS_H; refs[0].line = (j + 1) >> 1; refs[0].pos = i;
		refs[1].cls = FA_CLASS_V; refs[1].line = (i + 1) >> 1; refs[1].pos = j;
		refs[2].cls = FA_CLASS_C; refs[2].line = j >> 1;       refs[2].pos = i >> 1;
		return 3;
	}
	if (primary == FLIPAA_PRIMARY_CORNERS) {
		/* upper left, upper right, lower left, lower right of an
		 * even/even pixel, mirrored by parity like every pattern: the
		 * slot that holds a row's lower corners holds the next row's
		 * upper ones, so a row reads the row before's encodings */
		const int a = i & 1, b = j & 1;
		refs[0].cls = FA_CLASS_H; refs[0].line = j + b;     refs[0].pos = i + a;
		refs[1].cls = FA_CLASS_H; refs[1].line = j + b;     refs[1].pos = i + 1 - a;
		refs[2].cls = FA_CLASS_H; refs[2].line = j + 1 - b; refs[2].pos = i + a;
		refs[3].cls = FA_CLASS_H; refs[3].line = j + 1 - b; refs[3].pos = i + 1 - a;
		return 4;
	}
	/* FLIPQUAD: top, right, bottom, left edge */
	refs[0].cls = FA_CLASS_H; refs[0].line = j;     refs[0].pos = i;
	refs[1].cls = FA_CLASS_V; refs[1].line = i + 1; refs[1].pos = j;
	refs[2].cls = FA_CLASS_H; refs[2].line = j + 1; refs[2].pos = i;
	refs[3].cls = FA_CLASS_V; refs[3].line = i;     refs[3].pos = j;
	return 4;
}
/* A sample's position in the image (pixel centres at integers).  Inline:
 * the presample pass asks for every primary sample's. */
static inline void fa_sample_position(flipaa_primary primary, const fa_ref *r, double *x, double *y)
{
	const double a = FLIPAA_FLIPQUAD_A;
	if (primary == FLIPAA_PRIMARY_FLIPTRI) {
		switch (r->cls) {
		case FA_CLASS_H: *x = r->pos;                *y = 2.0 * r->line - 0.5; break;
		case FA_CLASS_V: *x = 2.0 * r->line - 0.5;   *y = r->pos;              break;
		default:         *x = 2.0 * r->pos + 0.5;    *y = 2.0 * r->line + 0.5; break;
		}
		return;
	}
	if (primary == FLIPAA_PRIMARY_CORNERS) {
		*x = r->pos - 0.5;
		*y = r->line - 0.5;
		return;
	}
	if (r->cls == FA_CLASS_H) {
		double u = ((r->pos + r->line) & 1) ? 1.0 - a : a;
		*x = r->pos - 0.5 + u;
		*y = r->line - 0.5;
	} else {
		double v = ((r->pos + r->line) & 1) ? a : 1.0 - a;
		*x = r->line - 0.5;
		*y = r->pos - 0.5 + v;
	}
}
/* The store of the pixels of `pix`; with `halo` (FLIPAA_FLAG_HALO) also the
 * H samples one position left and right of each H line's and the V samples
 * one position above and below each V line's, as far as `halo` (the image)
 * reaches: the neighbours' samples that pix's border pixels compare. */
void fa_store_ranges(flipaa_primary primary, const flipaa_rect *pix, const flipaa_rect *halo, fa_store *st);
static inline size_t fa_store_index(const fa_store *st, const fa_ref *r)
{
	const fa_class_range *c = &st->cls[r->cls];
	return c->base + (size_t)(r->line - c->line0) * c->line_step + (size_t)(r->pos - c->pos0) * c->pos_step;
}
/* The store indices of the primary samples of pixels (x0 .. x0 + n - 1, j):
 * idx[s * n + p] = fa_store_index(st, slot s of pixel x0 + p).  A row's
 * stages read the store through it, so they can take a sample's work once
 * where neighbours share it.  Returns k. */
int fa_row_indices(flipaa_primary primary, const fa_store *st, int x0, int j, int n, size_t *idx);
/* The pixel of `win` that owns a sample in frame mode. */
void fa_sample_owner(flipaa_primary primary, const flipaa_rect *win, const fa_ref *r, int *ox, int *oy);
/* Refinement points for pixel (i, j), mirrored by parity: *u and *v point
 * at the pattern's constant tables; stratum is the side of one jitter cell.
 * Returns 0 (*u, *v NULL), 4 or 16. */
int fa_refine_points(flipaa_refine refine, int i, int j, const double **u, const double **v, double *stratum);
/* Deterministic hash of a refinement sample, in [0, 1): a 64-bit mix
 * (splitmix64 finaliser constants) of the sample's name, so the same
 * position always gets the same offset, whatever the tiling.  Inline: a
 * refined pixel asks for two per point. */
static inline double fa_jitter_hash(int i, int j, int level, int s, int axis)
{
	uint64_t h = (uint64_t)(uint32_t)i * 0x9E3779B97F4A7C15ull;
	h ^= (uint64_t)(uint32_t)j * 0xC2B2AE3D27D4EB4Full;
	h ^= (uint64_t)(level * 64 + s * 2 + axis) * 0x165667B19E3779F9ull;
	h ^= h >> 30;
	h *= 0xBF58476D1CE4E5B9ull;
	h ^= h >> 27;
	h *= 0x94D049BB133111EBull;
	h ^= h >> 31;
	return (double)(h >> 11) * (1.0 / 9007199254740992.0);
}

/* The gradient between two encoded colours (r, g, b, t) in integer units,
 * |dr| + |dg| + |db| + |dt| (POV-Ray's own colour distance; t is 0 without
 * transmit): the specification every kernel follows. */
static inline uint32_t fa_gradient_scalar(const uint16_t a[4], const uint16_t b[4])
{
	uint32_t g = 0;
	int ch;
	for (ch = 0; ch < 4; ch++)
		g += (uint32_t)(a[ch] > b[ch] ? a[ch] - b[ch] : b[ch] - a[ch]);
	return g;
}
/* The same sum in one register where SSE2 is there (every x86-64): the
 * refinement's pair searches call it millions of times a frame (in scalar
 * form it was 84 M of fa_edge_resolve's 159 M instructions on a 512x512
 * 16-pixel checker).  test_isa holds it to the scalar form. */
static inline uint32_t fa_gradient(const uint16_t a[4], const uint16_t b[4])
{
#if defined(__SSE2__)
	__m128i x = _mm_loadl_epi64((const __m128i *)(const void *)a);
	__m128i y = _mm_loadl_epi64((const __m128i *)(const void *)b);
	/* |x - y| per lane: one of the two saturating differences is 0 */
	__m128i d = _mm_or_si128(_mm_subs_epu16(x, y), _mm_subs_epu16(y, x));
	d = _mm_unpacklo_epi16(d, _mm_setzero_si128());
	d = _mm_add_epi32(d, _mm_shuffle_epi32(d, 0x4e)); /* lanes 0+2, 1+3 */
	d = _mm_add_epi32(d, _mm_shuffle_epi32(d, 0xb1)); /* all four */
	return (uint32_t)_mm_cvtsi128_si32(d);
#else
	return fa_gradient_scalar(a, b);
#endif
}

/* fa_gradient of two pairs, a0-b0 into *g0 and a1-b1 into *g1, in one
 * register: the escalation's pair test asks for ten or so a pixel.  The
 * sum of the four 16-bit differences of each pair is that of their low
 * bytes plus 256 times that of their high bytes, which psadbw sums. */
static inline void fa_gradient2(const uint16_t a0[4], const uint16_t b0[4], const uint16_t a1[4],
                                const uint16_t b1[4], uint32_t *g0, uint32_t *g1)
{
#if defined(__SSE2__)
	const __m128i zero = _mm_setzero_si128();
	const __m128i x = _mm_unpacklo_epi64(_mm_loadl_epi64((const __m128i *)(const void *)a0),
	                                     _mm_loadl_epi64((const __m128i *)(const void *)a1));
	const __m128i y = _mm_unpacklo_epi64(_mm_loadl_epi64((const __m128i *)(const void *)b0),
	                                     _mm_loadl_epi64((const __m128i *)(const void *)b1));
	const __m128i d = _mm_or_si128(_mm_subs_epu16(x, y), _mm_subs_epu16(y, x));
	const __m128i lo = _mm_sad_epu8(_mm_and_si128(d, _mm_set1_epi16(0xff)), zero);
	const __m128i hi = _mm_sad_epu8(_mm_srli_epi16(d, 8), zero);
	const __m128i g = _mm_add_epi64(lo, _mm_slli_epi64(hi, 8));
	*g0 = (uint32_t)_mm_cvtsi128_si32(g);
	*g1 = (uint32_t)_mm_cvtsi128_si32(_mm_shuffle_epi32(g, 0x0e));
#else
	*g0 = fa_gradient_scalar(a0, b0);
	*g1 = fa_gradient_scalar(a1, b1);
#endif
}

/* ---- per-ISA kernels --------------------------------------------------- */
/* Gradient job for n pixels with k primary samples each: encoded channel ch
 * of slot s of pixel p is e[(s * 4 + ch) * stride + p]. */
typedef struct fa_grad_job {
	int n, k, stride;
	int nch;          /* channels compared: 3 (the transmit rows not read, as
	                     where every transmit is 0) or 4 */
	const uint16_t *e;
	uint32_t *gmax;   /* [n] largest pair-wise gradient */
	uint32_t *gsum;   /* [n] sum of the pair-wise gradients */
} fa_grad_job;

/* Resolve job for n pixels with k primary samples each.  Sample s of pixel
 * p is the record of rec floats at c + rec * i, i = idx[s * n + p] (idx
 * NULL: i = s * n + p): r, g, b and, where rec is 4, transmit (rec 3 is the
 * store's own record, whose transmit is 0 here).  For each channel ch of
 * r, g, b, transmit:
 *     v = (pw[p] * psum + rsum[p * FA_CH + ch]) / count[p]   (count 0 gives 0)
 * with psum = ((c_0 + c_1) + c_2) (+ c_3), and out[p * 5 .. p * 5 + 4] =
 * r, g, b, 0 (filter: not carried), transmit: flipaa_render_tile's pixels.
 * With rec 3 the SIMD twins load 16 bytes a record, so c must have one
 * readable float past its last record (the stores keep one). */
typedef struct fa_resolve_job {
	int n, k, rec;
	const float *c;
	const size_t *idx;
	const float *rsum;       /* [n][FA_CH] */
	const float *count;
	const float *pw;
	float *out;              /* [n][5] */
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
	/* FLIPAA_FLAG_HALO: per halo sample (FA_HALO_*), the slot of the
	 * pixel's sample nearest to it (of all seven; of the primaries alone)
	 * and the corner of the pixel where its line enters (0..3, numbered as
	 * the quadrants: the one quadrant it lies beside) */
	uint8_t halo_slot[4], halo_prim[4], halo_corner[4];
} fa_qlayout;
/* patterns.c: the layout of pixel parity (i & 1, j & 1). */
void fa_quadrant_layout(const flipaa_config *cfg, int i_odd, int j_odd, fa_qlayout *out);

/* FLIPAA_FLAG_HALO where it applies: a second level after RGSS-4 or
 * N-rooks on FLIPTRI (its edge samples are the halo's lines); elsewhere the
 * flag changes nothing, like FLIPAA_FLAG_QUADRANTS without escalation. */
static inline int fa_halo_on(const flipaa_config *cfg)
{
	return (cfg->flags & FLIPAA_FLAG_HALO) && cfg->primary == FLIPAA_PRIMARY_FLIPTRI &&
	       (cfg->refine == FLIPAA_REFINE_RGSS4 || cfg->refine == FLIPAA_REFINE_NROOKS16) &&
	       cfg->escalate != FLIPAA_REFINE_NONE;
}

/* FLIPAA_FLAG_NOISE_TREE where it applies: fast's refinement (RGSS-4 with
 * quadrant escalation on FLIPTRI) with the halo, whose four samples the
 * noise test needs beside the three primaries (three alone always show two
 * levels); elsewhere the flag changes nothing. */
static inline int fa_noise_tree_on(const flipaa_config *cfg)
{
	return (cfg->flags & FLIPAA_FLAG_NOISE_TREE) && fa_halo_on(cfg) && cfg->refine == FLIPAA_REFINE_RGSS4 &&
	       (cfg->flags & FLIPAA_FLAG_QUADRANTS);
}

/* ---- small helpers shared by the files ---------------------------------- */
static inline int fa_imin(int a, int b) { return a < b ? a : b; }
static inline int fa_imax(int a, int b) { return a > b ? a : b; }
static inline uint32_t fa_umax(uint32_t a, uint32_t b) { return a > b ? a : b; }
/* lo <= v <= hi; false for NaN */
static inline int fa_in_range(double v, double lo, double hi) { return v >= lo && v <= hi; }
static inline int fa_rect_valid(const flipaa_rect *r) { return r->x0 < r->x1 && r->y0 < r->y1; }
static inline int fa_rect_inside(const flipaa_rect *r, const flipaa_rect *outer)
{
	return r->x0 >= outer->x0 && r->y0 >= outer->y0 && r->x1 <= outer->x1 && r->y1 <= outer->y1;
}
/* *out = a * b; 0 (and *out untouched) if that overflows size_t */
static inline int fa_mul_size(size_t a, size_t b, size_t *out)
{
	if (a != 0 && b > SIZE_MAX / a)
		return 0;
	*out = a * b;
	return 1;
}
/* Pair-wise gradients per pixel: 3 pairs of FLIPTRI's samples, 6 of
 * FLIPQUAD's or CORNERS'. */
static inline int fa_primary_pairs(flipaa_primary primary)
{
	return primary == FLIPAA_PRIMARY_FLIPTRI ? 3 : 6;
}
/* One of the primary patterns. */
static inline int fa_primary_known(flipaa_primary primary)
{
	return (unsigned)primary <= FLIPAA_PRIMARY_CORNERS;
}

/* ---- trace.c: the display encoding ---------------------------------------- */
/* enc(c) = (uint16)(powf(c, inv_gamma) * FA_ENC_ONE + 0.5f) for 0 < c < 1
 * (0 below, FA_ENC_ONE from 1 on), by table: up[k] is the smallest float
 * whose enc is at least k, found with powf itself, so enc(c) is the number
 * of up[] at or below c (enc is monotone in c; test_encode checks every
 * float against powf).  An index by the float's exponent and top mantissa
 * bits starts the count one step short of it at most (one_step). */
#define FA_ENC_OCTAVES 127   /* exponent fields 0 (subnormal) .. 126 below 1 */
typedef struct fa_encoder {
	float inv_gamma;
	int linear;                    /* inv_gamma == 1: no table */
	int one_step;                  /* no bucket holds two thresholds */
	int table_one_step;            /* !linear && one_step: fa_encode's short way */
	float *up;                     /* [FA_ENC_ONE + 2]: up[FA_ENC_ONE + 1] = 2 stops the count */
	uint16_t *start;               /* enc of each bucket's first float */
	uint32_t first[FA_ENC_OCTAVES];/* each exponent's first bucket */
	uint8_t shift[FA_ENC_OCTAVES]; /* mantissa bits dropped for its bucket */
	size_t bytes;                  /* of up and start */
} fa_encoder;

/* a float's bits and back */
static inline uint32_t fa_bits_of(float f)
{
	union { float f; uint32_t u; } v;
	v.f = f;
	return v.u;
}
static inline float fa_float_of(uint32_t u)
{
	union { float f; uint32_t u; } v;
	v.u = u;
	return v.f;
}

flipaa_status fa_encoder_init(const flipaa_config *cfg, fa_encoder *en);
void fa_encoder_free(const flipaa_config *cfg, fa_encoder *en);
/* The encoding by powf, the specification the table follows. */
uint16_t fa_encode_powf(float c, float inv_gamma);
/* fa_encode for every case: 0 and below, 1 and above, NaN (0), linear,
 * and a table whose buckets need counting. */
static inline uint16_t fa_encode_any(const fa_encoder *en, float c)
{
	uint32_t u, e;
	if (!(c > 0.0f))
		return 0;
	if (c >= 1.0f)
		return (uint16_t)FA_ENC_ONE;
	if (en->linear)
		return (uint16_t)(c * (float)FA_ENC_ONE + 0.5f);
	u = fa_bits_of(c);
	e = en->start[en->first[u >> 23] + ((u & 0x7fffffu) >> en->shift[u >> 23])];
	if (en->one_step)
		return (uint16_t)(e + (c >= en->up[e + 1]));
	while (c >= en->up[e + 1])
		e++;
	return (uint16_t)e;
}

static inline uint16_t fa_encode(const fa_encoder *en, float c)
{
	/* the common case first: 0 < c < 1 (the bits of the positive floats
	 * below 1, in one unsigned compare) with a one-step table */
	const uint32_t u = fa_bits_of(c);
	if (u - 1u < 0x3f7fffffu && en->table_one_step) {
		const uint32_t e = en->start[en->first[u >> 23] + ((u & 0x7fffffu) >> en->shift[u >> 23])];
		return (uint16_t)(e + (c >= en->up[e + 1]));
	}
	return fa_encode_any(en, c);
}

/* nonzero if one of r, g, b, t is NaN or infinite */
static inline int fa_nonfinite(float r, float g, float b, float t)
{
	/* x - x is +0 for a finite x and NaN for an infinite or NaN one, so
	 * one compare tests all four channels without a branch (every
	 * gathered sample is tested; the library never builds with
	 * -ffinite-math-only, which would fold x - x) */
	float z = (r - r) + (g - g) + (b - b) + (t - t);
	return z != z;
}
/* The same of a stored colour with transmit t. */
static inline int fa_stored_bad(const fa_stored *s, float t)
{
	return fa_nonfinite(s->c[0], s->c[1], s->c[2], t);
}
/* The same of store sample i. */
static inline int fa_store_bad(const fa_store *st, size_t i)
{
	return fa_stored_bad(&st->s[i], fa_store_t(st, i));
}

/* ---- the frame --------------------------------------------------------- */
typedef struct fa_refiner fa_refiner;

struct flipaa_frame {
	flipaa_config cfg;
	int width, height;
	flipaa_rect win;
	const fa_kernels *k;
	fa_encoder enc;

	fa_store store;           /* FRAME mode only */
	uint8_t *decision;        /* FRAME mode: one byte per pixel of the window
	                             (row-major), inside store's allocation: the
	                             gradient bucket after the presample pass
	                             (fa_grad_bucket), the FA_DECIDE_* bits after
	                             flipaa_frame_finish_presample */
	int presample_done;
	/* FRAME mode's render pass gives the store's pages back to the system
	 * as soon as no tile left to render reads them (frame.c,
	 * fa_rows_rendered), so the store shrinks while the renderer's image
	 * grows: rows_left[r] is the number of pixels of window row r not yet
	 * rendered, rows_done the rows before the first with some left; only
	 * the thread holding release_busy advances it.  released[c] is the
	 * store index (from the class's base; FA_CLASSES: the decision index)
	 * up to which class c is given back.  NULL rows_left: nothing is
	 * given back (one-pass modes, a caller's allocator, no madvise). */
	atomic_int *rows_left;
	atomic_int rows_done;
	atomic_flag release_busy;
	size_t released[FA_CLASSES + 1];
	int threshold_known;
	double threshold;         /* gradient units */
	uint64_t refine_above;    /* integer units: refine when a gradient exceeds it */
	uint64_t escalate_above;  /* integer units: escalate when a range or pair exceeds it */
	const fa_refiner *refiner;/* chosen once from cfg; NULL when cfg.refine is NONE */
	int halo;                 /* fa_halo_on(&cfg), taken once: a refined pixel asks it often */
	fa_qlayout quad[4];       /* FLIPAA_FLAG_QUADRANTS: by parity i&1 | (j&1)<<1 */
	/* each primary slot's position in a pixel, by the same parity
	 * (flipaa_primary_points): the patterns' points are quarters, so these
	 * are exactly what x - (i - 0.5) gives every pixel of that parity
	 * (test_patterns, parity_positions) */
	double prim_u[4][4], prim_v[4][4];

	atomic_uint_fast64_t grad_sum;   /* exact: integer gradient units */
	atomic_uint_fast64_t grad_count;

	/* handoff.c: the whole frame's sums, from the presample statistics of
	 * its windows; finish_presample takes the threshold from these */
	int totals_given;
	uint64_t given_sum, given_count;
};

/* frame.c: the frame's allocator (cfg->allocator or malloc) */
void *fa_alloc(const flipaa_config *cfg, size_t size);
void fa_free(const flipaa_config *cfg, void *p);
/* frame.c: FRAME mode's render pass rendered the pixels of tile; gives back
 * the store's pages that no row still to render reads. */
void fa_rows_rendered(flipaa_frame *f, const flipaa_rect *tile);

/* ---- trace.c: packets to the caller and the samples they bring back ------ */
/* The four lanes' first-hit signals of a primary packet. */
typedef struct fa_hit {
	uint32_t object[4];
	float texture[4];
} fa_hit;

typedef struct fa_tracer {
	flipaa_trace_fn fn;
	void *user;
	flipaa_stats *stats;      /* the call's counters */
	fa_hit *hit;              /* non-NULL: primary packets ask for signals */
} fa_tracer;

typedef struct fa_packet {
	_Alignas(16) int valid[4];
	double x[4], y[4];
	float r[4], g[4], b[4], f[4], t[4];
} fa_packet;

void fa_tracer_init(fa_tracer *tr, flipaa_trace_fn fn, void *user, flipaa_stats *stats);
/* Hand p to the callback (nothing when no lane is active) and count its
 * rays by kind; returns the callback's answer (nonzero = abort). */
int fa_trace_packet(const fa_tracer *tr, fa_packet *p, unsigned kind);
/* Colour, encoded colour and non-finite flag of lane l of a traced packet
 * (below, inline: every refinement sample passes through it). */
static inline void fa_fill_sample(const flipaa_frame *fr, fa_sample *s, const fa_packet *p, int l);
/* The transmit the library keeps of lane l of a traced packet.  A
 * non-finite filter makes it NaN, so the sample stays non-finite as when
 * filter was kept: f - f is +0 for a finite f, and t + 0 equals t (a -0
 * becomes +0, which every use reads alike). */
static inline float fa_packet_t(const fa_packet *p, int l)
{
	return p->t[l] + (p->f[l] - p->f[l]);
}
/* Nonzero if every lane of a full packet is plain: r, g, b finite and
 * fa_packet_t exactly +0 (so f finite too; x - x is NaN for a NaN or
 * infinite x, +0 else: fa_nonfinite).  The presample stores such a packet's
 * colours and nothing else (trace.c). */
static inline int fa_packet_plain_scalar(const fa_packet *p)
{
	int l, ok = 1;
	for (l = 0; l < 4; l++) {
		const float tv = fa_packet_t(p, l);
		const float z = (p->r[l] - p->r[l]) + (p->g[l] - p->g[l]) + (p->b[l] - p->b[l]) + (tv - tv);
		ok &= (z == z) & (fa_bits_of(tv) == 0);
	}
	return ok;
}
#if defined(__SSE2__)
/* The four lanes of a traced packet in registers where SSE2 is there
 * (every x86-64): r, g, b, the transmits (fa_packet_t) in t; returns
 * fa_nonfinite's sum of x - x per lane, NaN in a lane with a non-finite
 * r, g, b or t and +0 else (the scalar forms' operations in their order). */
static inline __m128 fa_packet_lanes(const fa_packet *p, __m128 *r, __m128 *g, __m128 *b, __m128 *t)
{
	const __m128 f = _mm_loadu_ps(p->f);
	*r = _mm_loadu_ps(p->r);
	*g = _mm_loadu_ps(p->g);
	*b = _mm_loadu_ps(p->b);
	*t = _mm_add_ps(_mm_loadu_ps(p->t), _mm_sub_ps(f, f));
	return _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_sub_ps(*r, *r), _mm_sub_ps(*g, *g)), _mm_sub_ps(*b, *b)),
	                  _mm_sub_ps(*t, *t));
}
#endif
/* fa_packet_plain_scalar for the four lanes at once (fa_packet_lanes):
 * the presample 15 instructions a pixel cheaper than with the scalar form
 * (stages-ir, flat: 110.7 -> 95.5).  test_isa holds it to the scalar
 * form. */
static inline int fa_packet_plain(const fa_packet *p)
{
#if defined(__SSE2__)
	__m128 r, g, b, t;
	const __m128 z = fa_packet_lanes(p, &r, &g, &b, &t);
	const __m128 zero_t = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_castps_si128(t), _mm_setzero_si128()));
	return _mm_movemask_ps(_mm_and_ps(_mm_cmpord_ps(z, z), zero_t)) == 0xf;
#else
	return fa_packet_plain_scalar(p);
#endif
}
/* The transmit array of a frame store, or NULL (frame.c, handoff.c). */
float *fa_store_need_t(const flipaa_config *cfg, fa_store *st);

/* Store sample i as the refinement strategies see it. */
void fa_expand_sample(const flipaa_frame *fr, fa_sample *s, const fa_store *st, size_t i);
/* Encoded r, g, b, t of a finite colour (r, g, b, t) into e[0..3]. */
static inline void fa_encode_colour(const flipaa_frame *fr, const float c[4], uint16_t e[4]);
/* The same of a finite stored colour with transmit t. */
static inline void fa_encode_stored(const flipaa_frame *fr, const fa_stored *s, float t, uint16_t e[4]);
/* Trace the samples of st: in frame mode those owned by pixels of `own`,
 * in one-pass mode all of them (own == NULL). */
flipaa_status fa_trace_store(const flipaa_frame *fr, fa_store *st, const flipaa_rect *own,
                             const fa_tracer *tr);

/* ---- scratch.c: one allocation laid out for every per-call buffer ------- */
/* Gradients of one row of pixels (detect.c). */
typedef struct fa_rowbuf {
	int n;
	uint16_t *e;      /* [4 slots][4 ch][n] encoded primary samples */
	uint8_t *bad;     /* [n] some primary sample is non-finite */
	uint8_t *sbad;    /* [4 slots][n] this slot's sample is non-finite */
	size_t *idx;      /* [4 slots][n] store indices of this row's samples */
	size_t *idx_prev; /* [4 slots][n] those of the row before (swapped with idx) */
	/* the row e, sbad and idx_prev hold: a slot whose samples are the
	 * same in the next row is kept instead of encoded again */
	const fa_store *prev_st;
	int prev_x0, prev_n, prev_k;   /* prev_k == 0: nothing kept */
	uint32_t *gmax;   /* [n] largest pair-wise gradient */
	uint32_t *gsum;   /* [n] sum of the pair-wise gradients */
	uint8_t *sig;     /* [n] FA_SIG_* bits, NULL unless FLIPAA_FLAGS_SIGNALS */
} fa_rowbuf;

/* How much of each buffer a call needs; zero leaves a buffer out. */
typedef struct fa_scratch_size {
	size_t row;           /* pixels of the widest row of gradients */
	size_t decide;        /* pixels of the decision rectangle */
	size_t resolve;       /* pixels of one resolved row (with their colours) */
	size_t tile;          /* pixels of the staged output */
	size_t samples;       /* one-pass store samples */
	size_t memo;          /* entries of the encoding memo (a power of 2) */
} fa_scratch_size;

/* The encoding memo of a tile call: a store sample's encoding, by its store
 * index (direct mapped, key SIZE_MAX empty).  The halo test and a refined
 * pixel's gathering meet one primary sample up to eight times (as a
 * primary and as a neighbour's halo, from both pixels of a pair), and a
 * look-up costs about a tenth of fa_encode's table walk over three
 * channels.  A miss only encodes again, so the result is the same whatever
 * the memo holds. */
typedef struct fa_memo_entry {
	size_t key;
	uint16_t e[4];
} fa_memo_entry;

typedef struct fa_scratch {
	unsigned char *mem;   /* the one allocation; fa_scratch_free frees it */
	fa_rowbuf rb;         /* [row] */
	uint8_t *decision;    /* [decide] FA_DECIDE_* bits */
	float *prim_colour;   /* [4 slots][resolve][FA_CH ch] primary colours, gathered
	                         only where the store has transmits or non-finite samples */
	size_t *prim_idx;     /* [4 slots][resolve] their store indices */
	float *refined_sum;   /* [resolve][FA_CH ch] refinement samples' weighted sums */
	float *count;         /* [resolve] total weight of the pixel's samples */
	float *prim_weight;   /* [resolve] weight of each primary sample */
	fa_stored *samples;   /* [samples + 1]: one spare for the resolve's 16-byte loads */
	float *samples_t;     /* [samples] their transmits */
	fa_aux *aux;          /* [samples] with FLIPAA_FLAGS_SIGNALS, else NULL */
	float *out;           /* [tile][5] staged output (r, g, b, 0, t): written out only when the
	                         whole tile succeeded, so an aborted call writes nothing */
	uint8_t *counts;      /* [tile] staged sample counts */
	fa_memo_entry *memo;  /* [memo] encodings met (fa_memo_entry) */
	size_t memo_mask;     /* memo - 1 */
} fa_scratch;

flipaa_status fa_scratch_alloc(const flipaa_config *cfg, const fa_scratch_size *size, fa_scratch *sc);
void fa_scratch_free(const flipaa_config *cfg, fa_scratch *sc);

/* ---- detect.c: gradients and decisions ---------------------------------- */
/* Decision bits of a pixel. */
#define FA_DECIDE_SELF  0x1u  /* its own gradient exceeds the threshold (or a sample is bad) */
#define FA_DECIDE_BLOCK 0x2u  /* FLIPAA_FLAG_BLOCK2X2: some pixel of its aligned 2x2 block has SELF */
#define FA_DECIDE_REFINE (FA_DECIDE_SELF | FA_DECIDE_BLOCK)
/* what the first-hit signals did (counted; they never refine by themselves) */
#define FA_DECIDE_OBJECT 0x4u /* SELF from the object signal alone */
#define FA_DECIDE_QUIET  0x8u /* the colour gradient exceeds, the texture-aware one does not */
/* every primary sample finite and of one encoding (largest colour gradient
 * 0): a halo sample of a neighbour that is FLAT too has that encoding, as
 * 4-neighbours share a primary sample (FLIPTRI), so the halo test passes
 * them over (tile.c); never set with FLIPAA_FLAG_TEXTURE_GRADIENT */
#define FA_DECIDE_FLAT   0x10u

/* Gradients of the pixels (x0 .. x0 + rb->n - 1, j) from store st. */
void fa_row_gradients(const flipaa_frame *fr, const fa_store *st, int x0, int j, fa_rowbuf *rb);

/* Decide once (FRAME mode): the presample pass's reduction keeps one byte
 * per pixel, a monotone bucket of its largest gradient (FA_BUCKET_BAD for a
 * non-finite sample), so the decisions need no second gradient pass: a
 * bucket wholly above or below the threshold decides, and only the pixels
 * in the threshold's own bucket (1/16 of an octave of gradients) have
 * their gradients computed again. */
#define FA_BUCKET_BAD 255u
/* 16 buckets per octave: gradients below 16 are their own bucket, then
 * (n - 3) * 16 + the next 4 bits below the leading one of an n-bit
 * gradient; 4 * FA_ENC_ONE (18 bits) is bucket 239 at most.  Inline: the
 * presample's reduction calls it for every pixel. */
static inline uint8_t fa_grad_bucket(uint32_t g)
{
	int n;
	if (g < 16)
		return (uint8_t)g;
	n = 31 - __builtin_clz(g);
	return (uint8_t)(16 * (n - 3) + ((g >> (n - 4)) & 15));
}
/* The buckets of fr->decision into the decisions of the whole window. */
void fa_decide_frame(flipaa_frame *fr);
/* The decisions of the pixels of rect `decide` into sc->decision (row-major,
 * rect width per row), from the samples of st.  If mean_of is not NULL, the
 * gradient sums of its pixels are added to *gsum and their pair count to
 * *gcount (one-pass modes measure the frame mean on the way). */
void fa_decide(const flipaa_frame *fr, const fa_store *st, const flipaa_rect *decide,
               const flipaa_rect *mean_of, fa_scratch *sc, uint64_t *gsum, uint64_t *gcount);

/* ---- noise.c: the noise test (FLIPAA_FLAG_NOISE) ----------------------- */
/* Nonzero if the n finite samples s[0..n-1] look like noise (or a ramp)
 * rather than one edge; 0 if some sample is non-finite. */
int fa_noise_like(const fa_sample *const *s, int n);
/* After the 2x2 block decisions: the blocks of `decide` whose samples look
 * like noise are not refined as a whole (FA_DECIDE_BLOCK cleared). */
void fa_noise_blocks(const flipaa_frame *fr, const fa_store *st, const flipaa_rect *decide,
                     uint8_t *decision);

/* ---- resolve_edge.c: edge-directed reconstruction (FLIPAA_FLAG_EDGE) ---- */
#define FA_EDGE_MAX (4 + 16 + 16)
/* The samples of one refined pixel with their positions (u, v) in it: s[p]
 * points at the strategy's own record of the sample (a pointer, not a
 * copy: the records outlive the resolve, and the copies cost more than
 * the resolve's reads through the pointers). */
typedef struct fa_edge_set {
	int n;
	double u[FA_EDGE_MAX], v[FA_EDGE_MAX];
	const fa_sample *s[FA_EDGE_MAX];
} fa_edge_set;
/* If the samples fit one straight edge, the pixel's colour from the edge's
 * coverage into out and 1; else 0 (keep the box filter). */
int fa_edge_resolve(const fa_edge_set *es, float out[FA_CH]);
/* The most different pair of encodings s[0..n-1]->e (fa_gradient), the first
 * in (a, b) order at a tie, a < b: the pair that the search of every pair
 * finds.  Returns their gradient; 0 (a and b untouched) if all are equal. */
uint32_t fa_farthest_pair(const fa_sample *const *s, int n, int *a, int *b);

/* ---- signals.c: first-hit signals (FLIPAA_FLAGS_SIGNALS) ---------------- */
#define FA_SIG_OBJECT 0x1u   /* two of the pixel's primary samples hit different objects */
#define FA_SIG_COLOUR 0x2u   /* FLIPAA_FLAG_TEXTURE_GRADIENT: the colour gradient
                                (before the texture-aware one replaced it)
                                exceeds the frame's threshold */
static inline int fa_signals_on(const flipaa_config *cfg)
{
	return (cfg->flags & FLIPAA_FLAGS_SIGNALS) != 0;
}
/* After the kernel filled rb's gradients of the pixels (x0 .., j): set
 * rb->sig and, with FLIPAA_FLAG_TEXTURE_GRADIENT, replace gmax and gsum by
 * the texture-aware gradients. */
void fa_row_signals(const flipaa_frame *fr, const fa_store *st, int x0, int j, fa_rowbuf *rb);
/* Pixel (i, j)'s FA_SIG_OBJECT from store st; if gmax is not NULL and the
 * frame has FLIPAA_FLAG_TEXTURE_GRADIENT, also its texture-aware largest
 * gradient and gradient sum into *gmax, *gsum (what the row's detection,
 * the presample reduction and the frame's decisions all use). */
uint8_t fa_pixel_signals(const flipaa_frame *fr, const fa_store *st, int i, int j, uint32_t *gmax,
                         uint32_t *gsum);
/* A pixel's decision d (FA_DECIDE_SELF or 0, before the 2x2 block OR) with
 * its FA_SIG_* bits: the object signal refines, the colour one is counted;
 * the one rule of fa_decide and fa_decide_frame. */
uint8_t fa_signals_decide(uint8_t d, uint8_t sig);
/* Lane l of a traced primary packet's signals into *a. */
void fa_fill_aux(fa_aux *a, const fa_hit *hit, int l);

/* ---- refine.c: refinement strategies ------------------------------------ */
/* A pixel to refine, as the tile gathered it. */
typedef struct fa_pixel {
	int i, j;
	int k;                          /* primary samples (3 or 4) */
	const fa_sample *prim[4];       /* slots 0..k-1 */
	/* FLIPAA_FLAG_HALO: the neighbours' primary samples half a pixel
	 * outside (FA_HALO_*), halo_ok[h] where the image has one */
	fa_sample halo[4];
	uint8_t halo_ok[4];
	/* FLIPAA_FLAG_HALO: refined only because of its halo (its block
	 * left it alone) */
	uint8_t by_halo;
} fa_pixel;
/* The halo of pixel (i, j) (FLIPTRI): the H samples at positions i - 1 and
 * i + 1 of its own H line, the V samples at positions j - 1 and j + 1 of
 * its own V line. */
enum { FA_HALO_LEFT = 0, FA_HALO_RIGHT = 1, FA_HALO_UP = 2, FA_HALO_DOWN = 3 };

/* What a strategy adds to a refined pixel.  The tile resolves it to
 *   (prim_weight x sum of finite primaries + sum) / (finite primaries x prim_weight + weight)
 * with prim_weight = cfg.primary_weight when samples > 0, else 1. */
typedef struct fa_refined {
	float sum[FA_CH]; /* weighted sum of the refinement samples (r, g, b, t) */
	float weight;     /* their total weight */
	int samples;      /* finite refinement samples (the sample-count map) */
	int escalated;    /* nonzero if a second level was traced */
	int own_primaries;/* nonzero: sum and weight include the primary samples
	                     with their own weights (the tile adds them with 0)
	                     and samples counts every point of the pixel */
} fa_refined;

/* A refinement strategy: trace the extra samples of one refined pixel
 * through tr and fill *out; FLIPAA_ERROR_ABORTED when the callback aborts.
 * Strategies must be deterministic functions of the pixel, the frame and
 * the traced colours (never of the tile or thread), so images stay
 * independent of the tiling. */
typedef flipaa_status (*fa_refine_fn)(const flipaa_frame *fr, const fa_tracer *tr, void *call,
                                      const fa_pixel *px, fa_refined *out);
/* Optional per-call state of a strategy (`call` above): made at the start of
 * a tile call, freed at its end, never shared between calls. */
typedef flipaa_status (*fa_call_begin_fn)(const flipaa_frame *fr, void **call);
typedef void (*fa_call_end_fn)(const flipaa_frame *fr, void *call);

struct fa_refiner {
	const char *name;
	fa_refine_fn refine;
	fa_call_begin_fn begin;   /* NULL: no per-call state */
	fa_call_end_fn end;
};

/* ---- refine_tree.c: hierarchical refinement (FLIPAA_REFINE_TREE) -------- */
/* Points of the tree lattice are named by global lattice coordinates: pixel
 * i spans X = FA_TREE_RES * i .. FA_TREE_RES * (i + 1), so the trace
 * position is x = X / FA_TREE_RES - 0.5.  Points on pixel edges and corners
 * are therefore the same point for every pixel that has them. */
#define FA_TREE_RES (1 << FLIPAA_TREE_MAX_DEPTH)
extern const fa_refiner fa_refiner_tree;

/* The strategy a configuration asks for, chosen once by flipaa_frame_create;
 * NULL when cfg->refine is NONE (nothing is refined). */
const fa_refiner *fa_select_refiner(const flipaa_config *cfg);

static inline void fa_encode_colour(const flipaa_frame *fr, const float c[4], uint16_t e[4])
{
	e[0] = fa_encode(&fr->enc, c[0]);
	e[1] = fa_encode(&fr->enc, c[1]);
	e[2] = fa_encode(&fr->enc, c[2]);
	e[3] = fr->cfg.use_transmit ? fa_encode_powf(c[FA_CH_TRANSMIT], 1.0f) : 0;
}

static inline void fa_encode_stored(const flipaa_frame *fr, const fa_stored *s, float t, uint16_t e[4])
{
	e[0] = fa_encode(&fr->enc, s->c[0]);
	e[1] = fa_encode(&fr->enc, s->c[1]);
	e[2] = fa_encode(&fr->enc, s->c[2]);
	e[3] = fr->cfg.use_transmit ? fa_encode_powf(t, 1.0f) : 0;
}

/* s->c[4] set: its non-finite flag and encoding (0 where non-finite) */
static inline void fa_sample_encode(const flipaa_frame *fr, fa_sample *s)
{
	s->bad = (uint8_t)fa_nonfinite(s->c[0], s->c[1], s->c[2], s->c[3]);
	if (s->bad)
		s->e[0] = s->e[1] = s->e[2] = s->e[3] = 0;
	else
		fa_encode_colour(fr, s->c, s->e);
}

static inline void fa_fill_sample(const flipaa_frame *fr, fa_sample *s, const fa_packet *p, int l)
{
	s->c[0] = p->r[l];
	s->c[1] = p->g[l];
	s->c[2] = p->b[l];
	s->c[FA_CH_TRANSMIT] = fa_packet_t(p, l);
	fa_sample_encode(fr, s);
}

/* fa_fill_sample of lanes 0..n-1 of a traced packet into *s[0..n-1]: the
 * transmits (fa_packet_t) and the non-finite tests (fa_nonfinite) of the
 * four lanes in four-lane arithmetic, the same operations in the same
 * order, so the same bits.  For the refinement's packets of four lanes (a
 * corner packet, often of one lane, keeps fa_fill_sample: this measured
 * dearer there). */
static inline void fa_fill_packet(const flipaa_frame *fr, const fa_packet *p, int n, fa_sample *const s[4])
{
	unsigned bad = 0;
	int l;
#if defined(__SSE2__)
	{
		__m128 r, g, b, t;
		const __m128 z = fa_packet_lanes(p, &r, &g, &b, &t);
		bad = (unsigned)_mm_movemask_ps(_mm_cmpunord_ps(z, z));
		/* lanes into records: r, g, b, t of lane l in row l */
		_MM_TRANSPOSE4_PS(r, g, b, t);
		_mm_storeu_ps(s[0]->c, r);
		if (n > 1)
			_mm_storeu_ps(s[1]->c, g);
		if (n > 2)
			_mm_storeu_ps(s[2]->c, b);
		if (n > 3)
			_mm_storeu_ps(s[3]->c, t);
	}
#else
	for (l = 0; l < n; l++) {
		s[l]->c[0] = p->r[l];
		s[l]->c[1] = p->g[l];
		s[l]->c[2] = p->b[l];
		s[l]->c[FA_CH_TRANSMIT] = fa_packet_t(p, l);
		bad |= (unsigned)fa_nonfinite(s[l]->c[0], s[l]->c[1], s[l]->c[2], s[l]->c[3]) << l;
	}
#endif
	for (l = 0; l < n; l++) {
		s[l]->bad = (uint8_t)((bad >> l) & 1u);
		if (s[l]->bad)
			s[l]->e[0] = s[l]->e[1] = s[l]->e[2] = s[l]->e[3] = 0;
		else
			fa_encode_colour(fr, s[l]->c, s[l]->e);
	}
}

#endif /* FLIPAA_IMPL_H */
