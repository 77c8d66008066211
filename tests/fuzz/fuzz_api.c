/*
 * fuzz_api.c - libFuzzer target: random call sequences and bad arguments.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * The input is a program: each byte pair picks a public function and its
 * arguments (NULL pointers, empty or outside rectangles, short strides,
 * unknown enum values, NaN means, huge coordinates, an aborting callback),
 * applied to one of two frames in any order.  A small model of each frame
 * (mode, pass-1 finished, anything measured) predicts which statuses are
 * allowed; when several errors apply, any of them is accepted.  Nothing may
 * crash, leak or return an undocumented status.
 */
#include "fuzz_common.h"

#include <limits.h>

#define FA_NSLOTS 2
/* the primary patterns (FLIPTRI, FLIPQUAD, CORNERS); fz_enum also gives
 * values just beyond them */
#define FZ_PRIMARIES (FLIPAA_PRIMARY_CORNERS + 1)

typedef struct fa_slot {
	flipaa_frame *f;
	flipaa_config cfg;
	int W, H;
	flipaa_rect win;
	int done;        /* FRAME: finish_presample succeeded */
	int measured;    /* a mean exists */
	int *row_px;     /* FRAME mode: pixels of each window row rendered so far */
} fa_slot;

static void fa_slot_clear(fa_slot *sl)
{
	flipaa_frame_destroy(sl->f);
	sl->f = NULL;
	free(sl->row_px);
	sl->row_px = NULL;
}

/* FRAME mode gives the store back as rows complete (on Linux, with the
 * library's allocator, which these frames use), so a tile whose first row
 * lies in the leading rows rendered in full is refused (FLIPAA_ERROR_RECT).
 * A row's count is of the pixels its tiles rendered, overlaps (outside
 * the contract) counted twice, as flipaa.h says. */
static int fa_over_done_rows(const fa_slot *sl, const flipaa_rect *t)
{
#if defined(__linux__)
	int r, w = sl->win.x1 - sl->win.x0;
	if (!sl->row_px)
		return 0;
	for (r = 0; r <= t->y0 - sl->win.y0; r++)
		if (sl->row_px[r] != w)
			return 0;
	return 1;
#else
	(void)sl;
	(void)t;
	return 0;
#endif
}

typedef struct fa_cb {
	int abort_in;    /* abort at this packet (counting down); <0 never */
	long packets;
} fa_cb;

static int fa_trace(const flipaa_trace_args *a)
{
	fa_cb *c = (fa_cb *)a->user;
	int l;
	FZ_CHECK(a->active >= 1 && a->active <= 4);
	c->packets++;
	if (c->abort_in >= 0 && c->abort_in-- == 0)
		return 1;
	for (l = 0; l < 4; l++) {
		float v = (float)(fmod(fabs(a->x[l] * 0.37 + a->y[l] * 0.11), 1.0));
		a->r[l] = v;
		a->g[l] = 1.0f - v;
		a->b[l] = v * v;
		a->f[l] = 0.0f;
		a->t[l] = 0.0f;
	}
	return 0;
}

static int fa_int(fz_in *in)
{
	static const int edge[] = { 0, 1, -1, 2, 7, 8, 63, 64, 65, 65535, 65536, 65537, INT_MAX, INT_MIN,
	                            INT_MAX - 1, INT_MIN + 1 };
	uint8_t b = fz_u8(in);
	if (b < 160)
		return b % 40 - 4;
	if (b < 240)
		return edge[b % (sizeof edge / sizeof edge[0])];
	return (int)fz_u32(in);
}

/* FLIPAA_FUZZ_SKIP=huge-coords keeps coordinates within +-2^20 (int
 * overflow near INT_MIN/INT_MAX in patterns.c was found this way; the
 * pattern queries now reject such pixels, unique_primary_samples does not) */
static int fa_huge(int v)
{
	if (fz_skip("huge-coords") && (v > (1 << 20) || v < -(1 << 20)))
		return v % (1 << 20);
	return v;
}

/* a rectangle: mostly inside a w x h image, sometimes anything */
static flipaa_rect fa_rect(fz_in *in, int w, int h)
{
	flipaa_rect r;
	uint8_t b = fz_u8(in);
	if (w < 1) w = 1;
	if (h < 1) h = 1;
	if (b < 200) {
		r.x0 = fz_u8(in) % w;
		r.x1 = r.x0 + 1 + fz_u8(in) % (w - r.x0);
		r.y0 = fz_u8(in) % h;
		r.y1 = r.y0 + 1 + fz_u8(in) % (h - r.y0);
	} else {
		r.x0 = fa_int(in);
		r.y0 = fa_int(in);
		r.x1 = fa_int(in);
		r.y1 = fa_int(in);
	}
	return r;
}

static int fa_rect_ok(const flipaa_rect *r, const flipaa_rect *outer)
{
	return r->x0 < r->x1 && r->y0 < r->y1 && r->x0 >= outer->x0 && r->y0 >= outer->y0 &&
	       r->x1 <= outer->x1 && r->y1 <= outer->y1;
}

/* status s must be OK when no error applies, else one of the errors in mask */
static void fa_expect(flipaa_status s, unsigned mask, int ok_also_aborted, const char *what)
{
	FZ_CHECK(fz_status_known(s));
	if (mask == 0) {
		if (s == FLIPAA_OK || (ok_also_aborted && s == FLIPAA_ERROR_ABORTED))
			return;
	} else if (mask & (1u << s)) {
		return;
	}
	fprintf(stderr, "%s returned %d (%s); allowed mask 0x%x\n", what, (int)s, flipaa_status_string(s), mask);
	abort();
}

#define BIT(s) (1u << (s))

static void fa_random_config(fz_in *in, flipaa_config *cfg)
{
	flipaa_config_preset(cfg, (flipaa_preset)(fz_u8(in) % FLIPAA_PRESET_COUNT));
	cfg->threshold_mode = (flipaa_threshold_mode)fz_enum(in, 3, (int)(fz_u8(in) % 3));
	cfg->primary = (flipaa_primary)fz_enum(in, 2, cfg->primary);
	cfg->refine = (flipaa_refine)fz_enum(in, 3, cfg->refine);
	cfg->escalate = (flipaa_refine)fz_enum(in, 3, cfg->escalate);
	(void)fz_enum(in, 3, 0); /* was the gradient metric: keeps the corpus's byte layout */
	cfg->isa = (flipaa_isa)fz_enum(in, 4, cfg->isa);
	cfg->threshold_scale = fz_param(in, cfg->threshold_scale);
	cfg->threshold_fixed = fz_param(in, cfg->threshold_fixed);
	cfg->gamma = fz_param(in, cfg->gamma);
	cfg->jitter = fz_param(in, cfg->jitter);
	if (fz_u8(in) >= 200)
		cfg->flags = fz_u8(in);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	fz_in in = { data, size, 0 };
	fa_slot slot[FA_NSLOTS];
	fa_cb cb = { -1, 0 };
	int step, q;
	memset(slot, 0, sizeof slot);

	for (step = 0; step < 1024 && in.off < in.n; step++) {
		uint8_t op = fz_u8(&in), arg = fz_u8(&in);
		fa_slot *sl = &slot[arg & 1];
		int use_null_frame = (arg & 0x0e) == 0x0e; /* 1 in 8 */
		flipaa_frame *f = use_null_frame ? NULL : sl->f;
		flipaa_status s;
		cb.abort_in = (arg & 0xf0) == 0xf0 ? (int)(fz_u8(&in) % 64) : -1;

		switch (op % 18) {
		case 0: { /* create */
			flipaa_config cfg;
			flipaa_rect win;
			flipaa_frame *nf = (flipaa_frame *)&cb;
			unsigned mask = 0;
			int W, H, nullwin, nullcfg = (arg & 0x10) && (arg & 0x20), nullout = (arg & 0x40) && (arg & 0x80);
			flipaa_status cs;
			fa_random_config(&in, &cfg);
			W = fz_u8(&in) < 240 ? 1 + fz_u8(&in) % 48 : fa_int(&in);
			H = fz_u8(&in) < 240 ? 1 + fz_u8(&in) % 48 : fa_int(&in);
			/* keep valid frames small enough to trace (at most 2^16 pixels) */
			if (W >= 1 && H >= 1 && W <= FLIPAA_MAX_DIM && H <= FLIPAA_MAX_DIM && (int64_t)W * H > 65536)
				H = 1;
			nullwin = fz_u8(&in) < 100;
			win = fa_rect(&in, W, H);
			fa_slot_clear(sl);
			s = flipaa_frame_create(nullcfg ? NULL : &cfg, W, H, nullwin ? NULL : &win, nullout ? NULL : &nf);
			if (nullout) {
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_NULL);
				break;
			}
			if (nullcfg) {
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_NULL);
				FZ_CHECK(nf == NULL);
				break;
			}
			cs = flipaa_config_check(&cfg);
			FZ_CHECK(fz_status_known(cs));
			if (cs != FLIPAA_OK) {
				FZ_CHECK_STATUS(s, cs);
			} else {
				flipaa_rect whole = { 0, 0, W, H };
				int size_ok = W >= 1 && H >= 1 && W <= FLIPAA_MAX_DIM && H <= FLIPAA_MAX_DIM;
				if (!size_ok)
					mask |= BIT(FLIPAA_ERROR_SIZE);
				else if (!nullwin && !fa_rect_ok(&win, &whole))
					mask |= BIT(FLIPAA_ERROR_RECT);
				if (mask == 0 && s == FLIPAA_ERROR_ISA)
					FZ_CHECK(cfg.isa == FLIPAA_ISA_SSE2 || cfg.isa == FLIPAA_ISA_SSE41);
				else if (mask == 0 && s == FLIPAA_ERROR_NOMEM)
					; /* possible for a big frame */
				else
					fa_expect(s, mask, 0, "flipaa_frame_create");
			}
			if (s != FLIPAA_OK) {
				FZ_CHECK(nf == NULL);
				break;
			}
			FZ_CHECK(nf != NULL);
			sl->f = nf;
			sl->cfg = cfg;
			sl->W = W;
			sl->H = H;
			sl->win = nullwin ? (flipaa_rect){ 0, 0, W, H } : win;
			sl->done = 0;
			sl->measured = 0;
			if (cfg.threshold_mode == FLIPAA_THRESHOLD_FRAME) {
				sl->row_px = (int *)calloc((size_t)(sl->win.y1 - sl->win.y0), sizeof(int));
				FZ_CHECK(sl->row_px != NULL);
			}
			break;
		}
		case 1: /* destroy (NULL is fine) */
			if (f)
				fa_slot_clear(sl);
			else
				flipaa_frame_destroy(NULL);
			break;
		case 2: { /* presample */
			flipaa_rect t = fa_rect(&in, sl->W, sl->H);
			int nullt = (arg & 0x30) == 0x30, nulltr = (arg & 0xc0) == 0xc0;
			flipaa_stats st;
			unsigned mask = 0;
			memset(&st, 0, sizeof st);
			s = flipaa_presample(f, nullt ? NULL : &t, nulltr ? NULL : fa_trace, &cb, (arg & 0x20) ? NULL : &st);
			if (!f || nullt || nulltr) {
				mask = BIT(FLIPAA_ERROR_NULL);
			} else {
				if (sl->cfg.threshold_mode != FLIPAA_THRESHOLD_FRAME || sl->done)
					mask |= BIT(FLIPAA_ERROR_STATE);
				if (!fa_rect_ok(&t, &sl->win))
					mask |= BIT(FLIPAA_ERROR_RECT);
			}
			fa_expect(s, mask, cb.abort_in != -1 || s == FLIPAA_ERROR_ABORTED ? 1 : 0, "flipaa_presample");
			if (s == FLIPAA_ERROR_ABORTED)
				FZ_CHECK(mask == 0 && (arg & 0xf0) == 0xf0);
			break;
		}
		case 3: /* finish */
			s = flipaa_frame_finish_presample(f);
			if (!f)
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_NULL);
			else if (sl->cfg.threshold_mode != FLIPAA_THRESHOLD_FRAME || sl->done)
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_STATE);
			else {
				FZ_CHECK_STATUS(s, FLIPAA_OK);
				sl->done = 1;
				sl->measured = 1;
			}
			break;
		case 4: { /* render */
			flipaa_rect t = fa_rect(&in, sl->W, sl->H);
			int nullt = (arg & 0x30) == 0x30, nulltr = (arg & 0xc0) == 0xc0, nullo = (arg & 0x50) == 0x50;
			int64_t dx = (int64_t)t.x1 - t.x0, dy = (int64_t)t.y1 - t.y0;
			int tw = dx > 0 ? (dx > 1 << 20 ? 1 << 20 : (int)dx) : 1, th = dy > 0 ? (dy > 1 << 20 ? 1 << 20 : (int)dy) : 1;
			uint8_t sb = fz_u8(&in);
			size_t ostride = (size_t)(tw > 64 ? 64 : tw) * 5 + (sb % 3) - 1;
			size_t cstride = (size_t)(tw > 64 ? 64 : tw) + ((sb >> 2) % 3) - 1;
			int use_counts = (sb & 0x10) != 0;
			float *out = NULL;
			uint8_t *counts = NULL;
			unsigned mask = 0;
			int inside = f && !nullt && fa_rect_ok(&t, &sl->win);
			if (inside) {
				out = (float *)calloc((size_t)th * (ostride + 5) + 5, sizeof(float));
				counts = (uint8_t *)calloc((size_t)th * (cstride + 1) + 1, 1);
				FZ_CHECK(out && counts);
			} else {
				out = (float *)calloc(8, sizeof(float));
				counts = (uint8_t *)calloc(8, 1);
				FZ_CHECK(out && counts);
			}
			s = flipaa_render_tile(f, nullt ? NULL : &t, nulltr ? NULL : fa_trace, &cb, nullo ? NULL : out,
			                       ostride, use_counts ? counts : NULL, cstride, NULL);
			if (!f || nullt || nulltr || nullo) {
				mask = BIT(FLIPAA_ERROR_NULL);
			} else {
				if (!inside)
					mask |= BIT(FLIPAA_ERROR_RECT);
				if (inside && (ostride < (size_t)tw * 5 || (use_counts && cstride < (size_t)tw)))
					mask |= BIT(FLIPAA_ERROR_STRIDE);
				if (sl->cfg.threshold_mode == FLIPAA_THRESHOLD_FRAME && !sl->done)
					mask |= BIT(FLIPAA_ERROR_STATE);
				if (inside && fa_over_done_rows(sl, &t))
					mask |= BIT(FLIPAA_ERROR_RECT);
			}
			fa_expect(s, mask, 1, "flipaa_render_tile");
			if (s == FLIPAA_OK && sl->row_px)
				for (q = t.y0; q < t.y1; q++)
					sl->row_px[q - sl->win.y0] += t.x1 - t.x0;
			if (s == FLIPAA_ERROR_ABORTED)
				FZ_CHECK((arg & 0xf0) == 0xf0);
			if (s == FLIPAA_OK && sl->cfg.threshold_mode != FLIPAA_THRESHOLD_FRAME)
				sl->measured = 1;
			free(out);
			free(counts);
			break;
		}
		case 5: { /* threshold */
			double t = -1.0;
			int nullp = (arg & 0x30) == 0x30;
			s = flipaa_frame_threshold(f, nullp ? NULL : &t);
			if (!f || nullp)
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_NULL);
			else if (sl->cfg.threshold_mode == FLIPAA_THRESHOLD_FRAME && !sl->done)
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_STATE);
			else {
				FZ_CHECK_STATUS(s, FLIPAA_OK);
				FZ_CHECK(t >= 0.0 && t <= 4.0);
			}
			break;
		}
		case 6: { /* set previous mean */
			double m = fz_param(&in, 0.1);
			unsigned mask = 0;
			s = flipaa_frame_set_previous_mean(f, m);
			if (!f) {
				mask = BIT(FLIPAA_ERROR_NULL);
			} else {
				if (sl->cfg.threshold_mode != FLIPAA_THRESHOLD_PREVIOUS)
					mask |= BIT(FLIPAA_ERROR_STATE);
				if (!(m >= 0.0 && m <= 4.0))
					mask |= BIT(FLIPAA_ERROR_THRESHOLD);
			}
			fa_expect(s, mask, 0, "flipaa_frame_set_previous_mean");
			break;
		}
		case 7: { /* mean */
			double m = -1.0;
			int nullp = (arg & 0x30) == 0x30;
			s = flipaa_frame_mean(f, nullp ? NULL : &m);
			if (!f || nullp)
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_NULL);
			else if (!sl->measured)
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_STATE);
			else {
				FZ_CHECK_STATUS(s, FLIPAA_OK);
				FZ_CHECK(m >= 0.0 && m <= 4.0);
			}
			break;
		}
		case 8: /* bytes and isa */
			if (!f) {
				FZ_CHECK(flipaa_frame_bytes(NULL) == 0);
			} else {
				FZ_CHECK(flipaa_frame_bytes(f) >= sizeof(void *));
				FZ_CHECK(flipaa_frame_isa(f) >= FLIPAA_ISA_SCALAR && flipaa_frame_isa(f) <= FLIPAA_ISA_SSE41);
			}
			(void)flipaa_frame_isa(NULL);
			break;
		case 9: { /* status strings */
			const char *m = flipaa_status_string((flipaa_status)fa_int(&in));
			FZ_CHECK(m != NULL && m[0] != 0);
			for (q = FLIPAA_OK; q <= FLIPAA_ERROR_ISA; q++) {
				m = flipaa_status_string((flipaa_status)q);
				FZ_CHECK(m != NULL && strcmp(m, "unknown status") != 0);
			}
			break;
		}
		case 10: { /* preset names */
			char name[16];
			flipaa_preset p = (flipaa_preset)99;
			int len = fz_u8(&in) % 12, c;
			for (c = 0; c < len; c++)
				name[c] = (char)fz_u8(&in);
			name[len] = 0;
			if (arg & 0x10)
				strcpy(name, flipaa_preset_name((flipaa_preset)(fz_u8(&in) % FLIPAA_PRESET_COUNT)));
			s = flipaa_preset_from_name((arg & 0x20) && (arg & 0x40) ? NULL : name,
			                            (arg & 0x80) && (arg & 0x40) ? NULL : &p);
			if (((arg & 0x20) && (arg & 0x40)) || ((arg & 0x80) && (arg & 0x40))) {
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_NULL);
			} else if (s == FLIPAA_OK) {
				FZ_CHECK((unsigned)p < FLIPAA_PRESET_COUNT);
				FZ_CHECK(strcmp(flipaa_preset_name(p), name) == 0);
			} else {
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_PRESET);
				for (q = 0; q < FLIPAA_PRESET_COUNT; q++)
					FZ_CHECK(strcmp(flipaa_preset_name((flipaa_preset)q), name) != 0);
			}
			break;
		}
		case 11: { /* preset_name */
			int p = fa_int(&in);
			const char *n = flipaa_preset_name((flipaa_preset)p);
			FZ_CHECK((n != NULL) == (p >= 0 && p < FLIPAA_PRESET_COUNT));
			break;
		}
		case 12: { /* config_preset */
			flipaa_config cfg;
			int p = fa_int(&in);
			s = flipaa_config_preset((arg & 0x30) == 0x30 ? NULL : &cfg, (flipaa_preset)p);
			if ((arg & 0x30) == 0x30)
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_NULL);
			else if (p < 0 || p >= FLIPAA_PRESET_COUNT)
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_PRESET);
			else {
				FZ_CHECK_STATUS(s, FLIPAA_OK);
				FZ_CHECK_STATUS(flipaa_config_check(&cfg), FLIPAA_OK);
			}
			break;
		}
		case 13: { /* config_check */
			flipaa_config cfg;
			fa_random_config(&in, &cfg);
			FZ_CHECK_STATUS(flipaa_config_check(NULL), FLIPAA_ERROR_NULL);
			s = flipaa_config_check(&cfg);
			FZ_CHECK(fz_status_known(s));
			FZ_CHECK(s != FLIPAA_ERROR_NULL && s != FLIPAA_ERROR_NOMEM && s != FLIPAA_ERROR_STATE);
			break;
		}
		case 14: { /* stats_add */
			flipaa_stats a, b;
			memset(&a, 0, sizeof a);
			memset(&b, 0, sizeof b);
			b.pixels = fz_u32(&in);
			flipaa_stats_add(NULL, &b);
			flipaa_stats_add(&a, NULL);
			flipaa_stats_add(NULL, NULL);
			flipaa_stats_add(&a, &b);
			FZ_CHECK(a.pixels == b.pixels);
			break;
		}
		case 15: { /* unique sample counts of any rectangle */
			flipaa_rect r = fa_rect(&in, 64, 64);
			r.x0 = fa_huge(r.x0); r.y0 = fa_huge(r.y0); r.x1 = fa_huge(r.x1); r.y1 = fa_huge(r.y1);
			int prim = fz_enum(&in, FZ_PRIMARIES, arg & 1);
			uint64_t n = flipaa_unique_primary_samples((flipaa_primary)prim, (arg & 0x30) == 0x30 ? NULL : &r);
			if ((arg & 0x30) == 0x30 || r.x1 <= r.x0 || r.y1 <= r.y0 || prim < 0 || prim >= FZ_PRIMARIES ||
			    r.x0 < 0 || r.y0 < 0 || r.x1 > FLIPAA_MAX_DIM || r.y1 > FLIPAA_MAX_DIM) {
				FZ_CHECK(n == 0);
			} else {
				/* at least one sample per pixel for FLIPTRI and CORNERS,
				 * two for FLIPQUAD */
				uint64_t pw = (uint64_t)((int64_t)r.x1 - r.x0), ph = (uint64_t)((int64_t)r.y1 - r.y0);
				if (pw < (1u << 24) && ph < (1u << 24))
					FZ_CHECK(n >= pw * ph * (prim == FLIPAA_PRIMARY_FLIPQUAD ? 2u : 1u));
			}
			break;
		}
		case 16: { /* pattern points anywhere */
			double u[16], v[16];
			int i = fa_huge(fa_int(&in)), j = fa_huge(fa_int(&in)), n, pr = fz_enum(&in, FZ_PRIMARIES, arg & 1), rf = fz_enum(&in, 3, (arg >> 1) % 3);
			int inside = i >= 0 && i < FLIPAA_MAX_DIM && j >= 0 && j < FLIPAA_MAX_DIM;
			n = flipaa_primary_points((flipaa_primary)pr, i, j, u, v);
			FZ_CHECK(n == (!inside ? 0 : pr == FLIPAA_PRIMARY_FLIPTRI ? 3
			                     : pr == FLIPAA_PRIMARY_FLIPQUAD || pr == FLIPAA_PRIMARY_CORNERS ? 4 : 0));
			for (q = 0; q < n; q++)
				FZ_CHECK(u[q] >= 0.0 && u[q] <= 1.0 && v[q] >= 0.0 && v[q] <= 1.0);
			n = flipaa_refine_points((flipaa_refine)rf, i, j, u, v);
			FZ_CHECK(n == (!inside ? 0 : rf == 1 ? 4 : rf == 2 ? 16 : 0));
			for (q = 0; q < n; q++)
				FZ_CHECK(u[q] > 0.0 && u[q] < 1.0 && v[q] > 0.0 && v[q] < 1.0);
			break;
		}
		case 17: { /* threshold mode and ISA names (case 10 does presets) */
			char name[16];
			int isa = (arg & 0x08) != 0, count = isa ? FLIPAA_ISA_COUNT : FLIPAA_THRESHOLD_MODE_COUNT;
			int len = fz_u8(&in) % 12, c, nulls = (arg & 0x40) && (arg & 0xa0);
			flipaa_threshold_mode m = (flipaa_threshold_mode)99;
			flipaa_isa a = (flipaa_isa)99;
			int got;
			for (c = 0; c < len; c++)
				name[c] = (char)fz_u8(&in);
			name[len] = 0;
			if (arg & 0x10)
				strcpy(name, isa ? flipaa_isa_name((flipaa_isa)(fz_u8(&in) % count))
				                 : flipaa_threshold_mode_name((flipaa_threshold_mode)(fz_u8(&in) % count)));
			if (isa)
				s = flipaa_isa_from_name((arg & 0x20) && (arg & 0x40) ? NULL : name,
				                         (arg & 0x80) && (arg & 0x40) ? NULL : &a);
			else
				s = flipaa_threshold_mode_from_name((arg & 0x20) && (arg & 0x40) ? NULL : name,
				                                    (arg & 0x80) && (arg & 0x40) ? NULL : &m);
			got = isa ? (int)a : (int)m;
			if (nulls) {
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_NULL);
			} else if (s == FLIPAA_OK) {
				FZ_CHECK(got >= 0 && got < count);
				FZ_CHECK(strcmp(isa ? flipaa_isa_name(a) : flipaa_threshold_mode_name(m), name) == 0);
			} else {
				FZ_CHECK_STATUS(s, FLIPAA_ERROR_OPTION);
				FZ_CHECK(got == 99);
				for (q = 0; q < count; q++)
					FZ_CHECK(strcmp(isa ? flipaa_isa_name((flipaa_isa)q)
					                    : flipaa_threshold_mode_name((flipaa_threshold_mode)q), name) != 0);
			}
			break;
		}
		}
	}
	for (q = 0; q < FA_NSLOTS; q++)
		fa_slot_clear(&slot[q]);
	return 0;
}
