/*
 * test_isa.c - the SSE kernels give the scalar reference's bits.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * Two levels: the per-ISA kernels on painted inputs (every size 0..37, so
 * the vector bodies and the scalar tails both run; encoded values at 0 and
 * 65535; colours NaN, +-Inf, 1e30, negative, denormal, -0), and whole frames
 * of every preset (as shipped and with every flag on) and threshold mode
 * rendered with each ISA.
 */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"
#include "flipaa_impl.h"

static uint64_t rng = 88172645463325252ull;
static uint32_t next_u32(void)
{
	rng ^= rng << 13;
	rng ^= rng >> 7;
	rng ^= rng << 17;
	return (uint32_t)(rng >> 16);
}

static float paint_float(void)
{
	static const float specials[] = { 0.0f, -0.0f, 1.0f, 1e30f, -1e30f, 1e-40f, -1e-42f, -0.5f, 1e3f };
	uint32_t r = next_u32();
	switch (r % 16) {
	case 0: return NAN;
	case 1: return (r & 32) ? INFINITY : -INFINITY;
	case 2: case 3: return specials[(r >> 8) % 9];
	default: return (float)((r >> 8) & 0xffff) / 65536.0f * 2.0f - 0.25f;
	}
}

static uint16_t paint_u16(void)
{
	uint32_t r = next_u32();
	switch (r % 8) {
	case 0: return 0;
	case 1: return 65535;
	default: return (uint16_t)(r >> 8);
	}
}

/* n floats with the same bits, but any NaN for a NaN: the inputs have NaNs
 * and infinities, and which NaN an operation gives back where both of its
 * operands are NaN (or where it makes one, as 0 x inf) depends on the
 * order of its operands, which C leaves to the compiler for + and x.  No
 * NaN reaches a resolve in a frame (non-finite samples are left out). */
static int same_floats(const float *a, const float *b, int n)
{
	int q;
	for (q = 0; q < n; q++)
		if (memcmp(&a[q], &b[q], sizeof a[q]) && !(isnan(a[q]) && isnan(b[q])))
			return 0;
	return 1;
}

static void kernel_level(const fa_kernels *ref, const fa_kernels *k)
{
	int n, kk, trial;
	for (trial = 0; trial < 20; trial++)
		for (n = 0; n <= 37; n++)
			for (kk = 3; kk <= 4; kk++) {
				uint16_t e[16 * 40];
				uint32_t g1[40], s1[40], g2[40], s2[40];
				/* records of 3 or 4 floats; one float past the last */
				float c[4 * FA_CH * 40 + 1], rs[FA_CH * 40], cnt[40], pw[40], o1[40 * 5], o2[40 * 5];
				size_t idx[4 * 40];
				fa_resolve_job rj;
				int q, rec, indexed, nch;
				for (q = 0; q < 16 * 40; q++)
					e[q] = paint_u16();
				for (nch = 3; nch <= 4; nch++) {
					fa_grad_job gj = { n, kk, 40, nch, e, g1, s1 };
					fa_grad_job gk = { n, kk, 40, nch, e, g2, s2 };
					ref->gradients(&gj);
					k->gradients(&gk);
					if (memcmp(g1, g2, (size_t)n * 4) || memcmp(s1, s2, (size_t)n * 4)) {
						fprintf(stderr, "isa %d gradients differ: n %d k %d nch %d\n", (int)k->isa, n, kk, nch);
						tu_failures++;
					}
				}
				for (q = 0; q < 4 * FA_CH * 40 + 1; q++)
					c[q] = paint_float();
				/* any record, repeats too (neighbours share samples) */
				for (q = 0; q < 4 * 40; q++)
					idx[q] = next_u32() % (4 * 40);
				for (q = 0; q < FA_CH * 40; q++)
					rs[q] = paint_float();
				for (q = 0; q < 40; q++) {
					cnt[q] = (float)(next_u32() % 24);
					pw[q] = (next_u32() & 1) ? 1.0f : (float)(next_u32() % 5) * 0.25f;
				}
				for (rec = 3; rec <= 4; rec++)
					for (indexed = 0; indexed < 2; indexed++) {
						rj.n = n; rj.k = kk; rj.rec = rec; rj.c = c; rj.idx = indexed ? idx : NULL;
						rj.rsum = rs; rj.count = cnt; rj.pw = pw;
						memset(o1, 0x5a, sizeof o1);
						memset(o2, 0x5a, sizeof o2);
						rj.out = o1;
						ref->resolve(&rj);
						rj.out = o2;
						k->resolve(&rj);
						if (!same_floats(o1, o2, 40 * 5)) {
							fprintf(stderr, "isa %d resolve differs: n %d k %d rec %d indexed %d\n",
							        (int)k->isa, n, kk, rec, indexed);
							tu_failures++;
						}
					}
			}
}

/* Whole frames: each preset as shipped (for high that is whole-pixel
 * escalation, for fast per-quadrant) and with every flag on, in every
 * threshold mode and transmit setting; scalar and `isa` must give
 * the same image, counts, threshold and statistics.  Each shipped preset
 * must refine, and escalate where it has a second level, or the
 * comparison would not reach those paths. */
static void frame_level(flipaa_isa isa)
{
	const int w = 45, h = 33;
	int preset, all_flags, mode, tr;
	tu_scene sc = { 1, 4.0 };
	for (preset = 0; preset < FLIPAA_PRESET_COUNT; preset++)
		for (all_flags = 0; all_flags < 2; all_flags++) {
			uint64_t refined = 0, escalated = 0;
			flipaa_config shipped;
			flipaa_config_preset(&shipped, (flipaa_preset)preset);
			for (mode = 0; mode < 3; mode++)
				for (tr = 0; tr < 2; tr++) {
					flipaa_config cfg = shipped;
					float *a = malloc((size_t)w * h * 5 * 4), *b = malloc((size_t)w * h * 5 * 4);
					uint8_t ca[45 * 33], cb[45 * 33];
					double ta, tb;
					flipaa_stats sa = { 0 }, sb = { 0 };
					cfg.threshold_mode = (flipaa_threshold_mode)mode;
					cfg.use_transmit = tr;
					if (all_flags)
						cfg.flags = FLIPAA_FLAGS_ALL;
					cfg.isa = FLIPAA_ISA_SCALAR;
					CHECK_STATUS(tu_render(&cfg, w, h, NULL, 16, 8, tu_trace, &sc, a, ca, &sa, &ta), FLIPAA_OK);
					cfg.isa = isa;
					CHECK_STATUS(tu_render(&cfg, w, h, NULL, 16, 8, tu_trace, &sc, b, cb, &sb, &tb), FLIPAA_OK);
					if (memcmp(a, b, (size_t)w * h * 5 * 4) || memcmp(ca, cb, sizeof ca) ||
					    memcmp(&ta, &tb, sizeof ta) || memcmp(&sa, &sb, sizeof sa)) {
						fprintf(stderr, "isa %s frame differs: preset %s%s, mode %d, transmit %d\n",
						        isa == FLIPAA_ISA_SSE2 ? "sse2" : "sse4.1", flipaa_preset_name((flipaa_preset)preset),
						        all_flags ? " + every flag" : "", mode, tr);
						tu_failures++;
					}
					refined += sa.pixels_refined;
					escalated += sa.pixels_escalated;
					free(a);
					free(b);
				}
			if (refined == 0 || (shipped.escalate != FLIPAA_REFINE_NONE && escalated == 0)) {
				fprintf(stderr, "preset %s%s: %llu pixels refined, %llu escalated: the comparison misses a path\n",
				        flipaa_preset_name((flipaa_preset)preset), all_flags ? " + every flag" : "",
				        (unsigned long long)refined, (unsigned long long)escalated);
				tu_failures++;
			}
		}
}

/* fa_gradient (SSE2 where there is SSE2) against its scalar form, on
 * random colours with many 0 and 65535 channels (the extremes of the
 * saturating differences and of the widened sum) */
static void pair_gradient(void)
{
	int trial, ch;
	uint64_t wrong = 0;
	for (trial = 0; trial < 1000000; trial++) {
		uint16_t a[4], b[4];
		for (ch = 0; ch < 4; ch++) {
			a[ch] = paint_u16();
			b[ch] = paint_u16();
		}
		if (fa_gradient(a, b) != fa_gradient_scalar(a, b) && wrong++ < 5)
			fprintf(stderr, "fa_gradient %u, scalar %u for %u %u %u %u / %u %u %u %u\n", fa_gradient(a, b),
			        fa_gradient_scalar(a, b), a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]);
		/* fa_gradient2: this pair in the low half, another in the high */
		{
			uint16_t c[4], d[4];
			uint32_t g0, g1;
			for (ch = 0; ch < 4; ch++) {
				c[ch] = paint_u16();
				d[ch] = paint_u16();
			}
			fa_gradient2(a, b, c, d, &g0, &g1);
			if ((g0 != fa_gradient_scalar(a, b) || g1 != fa_gradient_scalar(c, d)) && wrong++ < 5)
				fprintf(stderr, "fa_gradient2 %u %u, scalar %u %u\n", g0, g1, fa_gradient_scalar(a, b),
				        fa_gradient_scalar(c, d));
		}
	}
	CHECK(wrong == 0);
}

/* fa_packet_plain against its scalar form on packets that are mostly
 * plain: each channel one of paint_float's values (NaN, infinities, -0,
 * huge and tiny ones among them) one time in 64, transmits 0, -0 or such a
 * value; both answers must come up often */
static float rarely_odd(float usual)
{
	return next_u32() % 64 == 0 ? paint_float() : usual;
}

static void packet_plain(void)
{
	int trial, l;
	uint64_t wrong = 0, plain = 0;
	for (trial = 0; trial < 200000; trial++) {
		fa_packet p;
		memset(&p, 0, sizeof p);
		for (l = 0; l < 4; l++) {
			p.r[l] = rarely_odd((float)(next_u32() % 1000) / 999.0f);
			p.g[l] = rarely_odd(0.5f);
			p.b[l] = rarely_odd(-0.0f);
			p.f[l] = rarely_odd(0.0f);
			p.t[l] = next_u32() % 8 == 0 ? -0.0f : rarely_odd(0.0f);
		}
		plain += (uint64_t)(fa_packet_plain_scalar(&p) != 0);
		if (!fa_packet_plain(&p) != !fa_packet_plain_scalar(&p) && wrong++ < 5)
			fprintf(stderr, "fa_packet_plain %d, scalar %d\n", fa_packet_plain(&p), fa_packet_plain_scalar(&p));
	}
	CHECK(wrong == 0);
	if (!(plain > 20000 && plain < 190000))
		fprintf(stderr, "packet_plain: %llu of 200000 plain\n", (unsigned long long)plain);
	CHECK(plain > 20000 && plain < 190000);
}

/* fa_farthest_pair against the search of every pair in (p, q) order that
 * it replaced: the same gradient and the same first pair at a tie, on sets
 * of 0 .. FA_EDGE_MAX samples whose channels take few values (ties in every
 * projection), many values, or the extremes 0 and 65535 */
static void farthest_pair(void)
{
	fa_sample s[FA_EDGE_MAX];
	const fa_sample *ps[FA_EDGE_MAX];   /* what fa_farthest_pair reads: s[p] */
	int trial, wrong = 0, i;
	for (i = 0; i < FA_EDGE_MAX; i++)
		ps[i] = &s[i];
	for (trial = 0; trial < 200000; trial++) {
		const int n = (int)(next_u32() % (FA_EDGE_MAX + 1)), mode = trial % 3;
		int p, q, ch, a = -1, b = -1, fa = -7, fb = -7;
		uint32_t best = 0, g;
		memset(s, 0, sizeof s);
		for (p = 0; p < n; p++)
			for (ch = 0; ch < 4; ch++)
				s[p].e[ch] = mode == 0 ? (uint16_t)(next_u32() % 3) : mode == 1 ? paint_u16()
				             : (uint16_t)(next_u32() % 2 ? 65535 : 0);
		if (trial % 5 == 0)   /* transmit unused: channel 3 is 0 */
			for (p = 0; p < n; p++)
				s[p].e[3] = 0;
		for (p = 0; p < n; p++)
			for (q = p + 1; q < n; q++)
				if ((g = fa_gradient_scalar(s[p].e, s[q].e)) > best) {
					best = g;
					a = p;
					b = q;
				}
		g = fa_farthest_pair(ps, n, &fa, &fb);
		if ((g != best || (best > 0 && (fa != a || fb != b)) || (best == 0 && (fa != -7 || fb != -7))) &&
		    wrong++ < 5)
			fprintf(stderr, "n %d: farthest pair %d %d (%u), every pair %d %d (%u)\n", n, fa, fb, g, a, b, best);
	}
	CHECK(wrong == 0);
}

int main(void)
{
	const fa_kernels *ref = fa_select_kernels(FLIPAA_ISA_SCALAR);
	int isa, tested = 0;
	CHECK(ref && ref->isa == FLIPAA_ISA_SCALAR);
	pair_gradient();
	packet_plain();
	farthest_pair();
	for (isa = FLIPAA_ISA_SSE2; isa <= FLIPAA_ISA_SSE41; isa++) {
		const fa_kernels *k = fa_select_kernels((flipaa_isa)isa);
		if (!k) {
			printf("ISA %d not available here\n", isa);
			continue;
		}
		kernel_level(ref, k);
		frame_level((flipaa_isa)isa);
		tested++;
	}
	{
		/* the environment override forces the reference for AUTO */
		flipaa_config cfg;
		flipaa_frame *f;
		setenv("FLIPAA_ISA", "scalar", 1);
		flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST);
		CHECK_STATUS(flipaa_frame_create(&cfg, 4, 4, NULL, &f), FLIPAA_OK);
		CHECK(flipaa_frame_isa(f) == FLIPAA_ISA_SCALAR);
		flipaa_frame_destroy(f);
		unsetenv("FLIPAA_ISA");
	}
	printf("compared %d SIMD ISA(s) with the scalar reference\n", tested);
	if (tested == 0 && !tu_failures)
		return 77;
	TU_DONE();
}
