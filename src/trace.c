/*
 * trace.c - rays to the caller's callback, four at a time, and the samples
 * they bring back: colour, display encoding and the non-finite flag.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "flipaa_impl.h"

#include <limits.h>

#include <math.h>
#include <string.h>

void fa_tracer_init(fa_tracer *tr, flipaa_trace_fn fn, void *user, flipaa_stats *stats)
{
	tr->fn = fn;
	tr->user = user;
	tr->stats = stats;
	tr->hit = NULL;
}

int fa_trace_packet(const fa_tracer *tr, fa_packet *p, unsigned kind)
{
	flipaa_trace_args a;
	int n = 0, l;
	for (l = 0; l < 4; l++)
		n += p->valid[l] != 0;
	if (n == 0)
		return 0;
	a.valid = p->valid;
	a.x = p->x;
	a.y = p->y;
	a.r = p->r;
	a.g = p->g;
	a.b = p->b;
	a.f = p->f;
	a.t = p->t;
	a.kind = kind;
	a.active = n;
	a.user = tr->user;
	a.object = NULL;
	a.texture = NULL;
	if (tr->hit && kind == FLIPAA_RAYS_PRIMARY) {
		for (l = 0; l < 4; l++) {
			tr->hit->object[l] = 0;
			tr->hit->texture[l] = 0.0f;
		}
		a.object = tr->hit->object;
		a.texture = tr->hit->texture;
	}
	tr->stats->packets++;
	tr->stats->active_lanes += (uint64_t)n;
	if (kind == FLIPAA_RAYS_PRIMARY)
		tr->stats->primary_rays += (uint64_t)n;
	else if (kind == FLIPAA_RAYS_REFINE)
		tr->stats->refine_rays += (uint64_t)n;
	else
		tr->stats->escalate_rays += (uint64_t)n;
	return tr->fn(&a);
}

uint16_t fa_encode_powf(float c, float inv_gamma)
{
	float e;
	if (!(c > 0.0f))
		return 0;
	if (c >= 1.0f)
		return (uint16_t)FA_ENC_ONE;
	e = inv_gamma == 1.0f ? c : powf(c, inv_gamma);
	return (uint16_t)(e * (float)FA_ENC_ONE + 0.5f);
}

/* The smallest float in (0, 1) whose encoding is at least k (1.0 if none),
 * walked to from the float whose bits are `guess` (a few floats), by
 * bisection if the guess is far off.  enc is monotone, so that float is
 * unique and the guess changes only the cost: an encoding the walk has
 * computed is not computed again. */
static uint32_t threshold_bits(uint32_t k, float ig, uint32_t u)
{
	const uint32_t one = 0x3f800000u;
	uint32_t lo, hi;
	int steps, known = 0;
	uint16_t enc_u = 0;
	if (u < 1) u = 1;
	if (u >= one) u = one - 1;
	for (steps = 0; steps < 64; steps++) {
		/* invariant sought: enc(u) >= k and enc(u - 1) < k */
		uint16_t e = known ? enc_u : fa_encode_powf(fa_float_of(u), ig);
		if (e >= k) {
			uint16_t below;
			if (u == 1)
				return u;
			below = fa_encode_powf(fa_float_of(u - 1), ig);
			if (below < k)
				return u;
			u--;
			known = 1;
			enc_u = below;
		} else {
			if (u == one - 1)
				return one;
			u++;
			known = 0;
		}
	}
	/* bisection over (0, 1): lo fails, hi passes */
	lo = 0;
	hi = one;
	while (hi - lo > 1) {
		uint32_t mid = lo + (hi - lo) / 2;
		if (fa_encode_powf(fa_float_of(mid), ig) >= k)
			hi = mid;
		else
			lo = mid;
	}
	return hi;
}

/* A guess at threshold k.  From k = 8192 on, the straight line through
 * thresholds k - 3 and k - 1: there the thresholds' bits are a smooth
 * function of k and the line lands on or next to the threshold.  Below,
 * where they lie far apart, the inverse in double precision.  (Gamma 2.5:
 * 164 675 powf and 8 191 pow calls for the 65 535 thresholds, against
 * 241 569 and 65 535 with the inverse everywhere and no memory of the
 * walk.) */
static uint32_t threshold_guess(const float *up, uint32_t k, float ig)
{
	if (k >= 8192) {
		uint32_t a = fa_bits_of(up[k - 3]), b = fa_bits_of(up[k - 1]);
		return b + (b - a + 1) / 2;
	} else {
		/* threshold_bits keeps the guess inside (0, 1) */
		return fa_bits_of((float)pow(((double)k - 0.5) / FA_ENC_ONE, 1.0 / (double)ig));
	}
}

flipaa_status fa_encoder_init(const flipaa_config *cfg, fa_encoder *en)
{
	const float ig = (float)(1.0 / cfg->gamma);
	uint32_t k, oct, nb, ns;
	uint32_t gap[FA_ENC_OCTAVES];
	int extra = 0;
	memset(en, 0, sizeof *en);
	en->inv_gamma = ig;
	en->linear = ig == 1.0f;
	if (en->linear)
		return FLIPAA_OK;
	ns = FA_ENC_ONE + 2;
	en->up = (float *)fa_alloc(cfg, (size_t)ns * sizeof(float));
	if (!en->up)
		return FLIPAA_ERROR_NOMEM;
	en->up[0] = 0.0f;
	for (k = 1; k <= FA_ENC_ONE; k++)
		en->up[k] = fa_float_of(threshold_bits(k, ig, threshold_guess(en->up, k, ig)));
	en->up[FA_ENC_ONE + 1] = 2.0f;
	/* per exponent, buckets no wider than the closest two thresholds in it,
	 * so a bucket holds one at most and fa_encode takes one step; past a
	 * budget of 2^18 buckets (a large 1/gamma) all are coarsened alike and
	 * fa_encode counts */
	memset(gap, 0xff, sizeof gap);
	for (k = 1; k < FA_ENC_ONE; k++) {
		uint32_t a = fa_bits_of(en->up[k]), b = fa_bits_of(en->up[k + 1]);
		if (b < 0x3f800000u && a >> 23 == b >> 23 && b - a < gap[a >> 23])
			gap[a >> 23] = b - a;
	}
	for (;;) {
		nb = 0;
		for (oct = 0; oct < FA_ENC_OCTAVES; oct++) {
			int s = 0;
			while (s < 23 && (2u << s) <= gap[oct])
				s++;
			s -= extra;
			en->shift[oct] = (uint8_t)(s > 23 ? 23 : s);
			en->first[oct] = nb;
			nb += 1u << (23 - en->shift[oct]);
		}
		if (nb <= (1u << 18))
			break;
		extra--;
	}
	en->one_step = extra == 0;
	en->table_one_step = en->one_step;
	en->start = (uint16_t *)fa_alloc(cfg, (size_t)nb * sizeof(uint16_t));
	if (!en->start) {
		fa_free(cfg, en->up);
		en->up = NULL;
		return FLIPAA_ERROR_NOMEM;
	}
	en->bytes = (size_t)ns * sizeof(float) + (size_t)nb * sizeof(uint16_t);
	/* each bucket's first float: the number of thresholds at or below it */
	k = 0;
	for (oct = 0; oct < FA_ENC_OCTAVES; oct++) {
		uint32_t b, n = 1u << (23 - en->shift[oct]);
		for (b = 0; b < n; b++) {
			float c = fa_float_of((oct << 23) | (b << en->shift[oct]));
			while (k < FA_ENC_ONE && en->up[k + 1] <= c)
				k++;
			en->start[en->first[oct] + b] = (uint16_t)k;
		}
	}
	return FLIPAA_OK;
}

void fa_encoder_free(const flipaa_config *cfg, fa_encoder *en)
{
	fa_free(cfg, en->up);
	fa_free(cfg, en->start);
	en->up = NULL;
	en->start = NULL;
}

void fa_expand_sample(const flipaa_frame *fr, fa_sample *s, const fa_store *st, size_t i)
{
	memcpy(s->c, st->s[i].c, sizeof st->s[i].c);
	s->c[FA_CH_TRANSMIT] = fa_store_t(st, i);
	fa_sample_encode(fr, s);
}

float *fa_store_need_t(const flipaa_config *cfg, fa_store *st)
{
	float *t = atomic_load_explicit(&st->t, memory_order_acquire), *none = NULL;
	size_t bytes;
	if (t)
		return t;
	if (!fa_mul_size(st->count, sizeof *t, &bytes))
		return NULL;
	t = (float *)fa_alloc(cfg, bytes);
	if (!t)
		return NULL;
	memset(t, 0, bytes);   /* the samples traced so far had transmit 0 */
	if (!atomic_compare_exchange_strong_explicit(&st->t, &none, t, memory_order_acq_rel, memory_order_acquire)) {
		fa_free(cfg, t);   /* another tile was first */
		return none;
	}
	return t;
}

/* The owner of a sample (fa_sample_owner) has one coordinate set by the
 * sample's line alone (y for H and C, x for V) and the other by its
 * position alone, each non-decreasing in it, so the samples `own` owns are
 * a range of lines by a range of positions.  owned_span narrows [*lo, *hi]
 * (lines when by_line, else positions; the other index fixed at `other`)
 * to the part whose owner coordinate lies in `own`; 0 if none does. */
static int owned_span(const flipaa_frame *fr, int c, const flipaa_rect *own, int by_line, int other, int *lo,
                      int *hi)
{
	const int use_x = (c == FA_CLASS_V) == by_line;
	int a = INT_MAX, b = INT_MIN, v;
	for (v = *lo; v <= *hi; v++) {
		fa_ref r = { c, by_line ? v : other, by_line ? other : v };
		int ox, oy, o;
		fa_sample_owner(fr->cfg.primary, &fr->win, &r, &ox, &oy);
		o = use_x ? ox : oy;
		if (o >= (use_x ? own->x0 : own->y0) && o < (use_x ? own->x1 : own->y1)) {
			a = fa_imin(a, v);
			b = fa_imax(b, v);
		}
	}
	if (a > b)
		return 0;
	*lo = a;
	*hi = b;
	return 1;
}

/* Lane l of a traced packet into store sample i, *ta the store's transmit
 * array as last seen (NULL: none yet; set when this transmit is the first
 * that is not 0); FLIPAA_ERROR_NOMEM if the array cannot be had. */
static inline flipaa_status fa_store_put(const flipaa_config *cfg, fa_store *st, float **ta, size_t i,
                                         const fa_packet *p, int l)
{
	const float tv = fa_packet_t(p, l);
	st->s[i].c[0] = p->r[l];
	st->s[i].c[1] = p->g[l];
	st->s[i].c[2] = p->b[l];
	if (!*ta && fa_bits_of(tv) != 0) {
		*ta = fa_store_need_t(cfg, st);
		if (!*ta)
			return FLIPAA_ERROR_NOMEM;
	}
	if (*ta)
		(*ta)[i] = tv;
	return FLIPAA_OK;
}

flipaa_status fa_trace_store(const flipaa_frame *fr, fa_store *st, const flipaa_rect *own,
                             const fa_tracer *tr_in)
{
	/* with signals the packets also bring back the first hits' signals */
	fa_tracer trh = *tr_in, *tr = &trh;
	fa_hit hit;
	int c;
	if (st->aux)
		trh.hit = &hit;
	for (c = 0; c < FA_CLASSES; c++) {
		const fa_class_range *cr = &st->cls[c];
		int l0 = cr->line0, l1 = cr->line0 + cr->nlines - 1;
		int p0 = cr->pos0, p1 = cr->pos0 + cr->npos - 1;
		int lg0, lg1, pg0, pg1, lg, pg;
		if (cr->nlines <= 0 || cr->npos <= 0)
			continue;
		if (own) {
			/* only the lines and positions whose owner can lie in `own`
			 * (a superset by one line; the owner test below decides),
			 * so a tile's cost does not grow with the frame */
			int m = fr->cfg.primary == FLIPAA_PRIMARY_FLIPTRI ? 2 : 1;
			int ol0, ol1, op0, op1;
			/* positions one further on each side: a halo sample
			 * (FLIPAA_FLAG_HALO) outside the window is owned by the
			 * border pixel next to it */
			if (c == FA_CLASS_H) {
				ol0 = own->y0 / m - 1; ol1 = own->y1 / m + 1; op0 = own->x0 - 1; op1 = own->x1;
			} else if (c == FA_CLASS_V) {
				ol0 = own->x0 / m - 1; ol1 = own->x1 / m + 1; op0 = own->y0 - 1; op1 = own->y1;
			} else {
				ol0 = own->y0 / 2 - 1; ol1 = own->y1 / 2 + 1; op0 = own->x0 / 2 - 1; op1 = own->x1 / 2 + 1;
			}
			l0 = fa_imax(l0, ol0); l1 = fa_imin(l1, ol1);
			p0 = fa_imax(p0, op0); p1 = fa_imin(p1, op1);
			if (l0 > l1 || p0 > p1)
				continue;
			if (!owned_span(fr, c, own, 1, p0, &l0, &l1) || !owned_span(fr, c, own, 0, l0, &p0, &p1))
				continue;
		}
		/* packets: 2x2 groups of (line, pos), aligned globally */
		lg0 = l0 >> 1;
		lg1 = l1 >> 1;
		pg0 = p0 >> 1;
		pg1 = p1 >> 1;
		for (lg = lg0; lg <= lg1; lg++) {
			for (pg = pg0; pg <= pg1; pg++) {
				fa_packet p;
				/* set for the valid lanes; zeroed so the compiler
				 * sees every lane set */
				size_t idx[4] = { 0, 0, 0, 0 };
				/* the group's first (line, pos), which may lie outside
				 * the store: the indices of its valid lanes step from it
				 * (unsigned arithmetic, as fa_store_index's) */
				const fa_ref r0 = { c, 2 * lg, 2 * pg };
				const size_t i0 = fa_store_index(st, &r0);
				float *ta;
				int l, any = 0;
				/* the group lies inside the ranges: most of them.  Its
				 * own loop, without the range test: one loop with a
				 * `full ||` test, or a helper shared by the two, cost
				 * 18 and 6 instructions a pixel more (stages-ir, flat) */
				const int full = 2 * lg >= l0 && 2 * lg + 1 <= l1 && 2 * pg >= p0 && 2 * pg + 1 <= p1;
				if (full) {
					for (l = 0; l < 4; l++) {
						const fa_ref r = { c, 2 * lg + (l >> 1), 2 * pg + (l & 1) };
						p.valid[l] = -1;
						idx[l] = i0 + (size_t)(l >> 1) * cr->line_step + (size_t)(l & 1) * cr->pos_step;
						fa_sample_position(fr->cfg.primary, &r, &p.x[l], &p.y[l]);
					}
					any = 1;
				} else {
					for (l = 0; l < 4; l++) {
						fa_ref r;
						r.cls = c;
						r.line = 2 * lg + (l >> 1);
						r.pos = 2 * pg + (l & 1);
						p.valid[l] = 0;
						p.x[l] = p.y[l] = 0.0;
						if (r.line < l0 || r.line > l1 || r.pos < p0 || r.pos > p1)
							continue;
						p.valid[l] = -1;
						idx[l] = i0 + (size_t)(l >> 1) * cr->line_step + (size_t)(l & 1) * cr->pos_step;
						fa_sample_position(fr->cfg.primary, &r, &p.x[l], &p.y[l]);
						any = 1;
					}
				}
				if (!any)
					continue;
				if (fa_trace_packet(tr, &p, FLIPAA_RAYS_PRIMARY))
					return FLIPAA_ERROR_ABORTED;
				/* another tile may have set the transmit array meanwhile */
				ta = atomic_load_explicit(&st->t, memory_order_acquire);
				if (full && !ta && !st->aux) {
					/* four lanes, and nothing to do beyond their colours
					 * where every transmit is 0 and every channel finite */
					if (fa_packet_plain(&p)) {
						for (l = 0; l < 4; l++) {
							st->s[idx[l]].c[0] = p.r[l];
							st->s[idx[l]].c[1] = p.g[l];
							st->s[idx[l]].c[2] = p.b[l];
						}
						continue;
					}
				}
				for (l = 0; l < 4; l++) {
					/* idx[l] is set for valid lanes only */
					if (!p.valid[l])
						continue;
					if (fa_store_put(&fr->cfg, st, &ta, idx[l], &p, l) != FLIPAA_OK)
						return FLIPAA_ERROR_NOMEM;
					if (st->aux)
						fa_fill_aux(&st->aux[idx[l]], &hit, l);
					if (fa_stored_bad(&st->s[idx[l]], fa_packet_t(&p, l))) {
						tr->stats->nonfinite_samples++;
						fa_store_saw_nonfinite(st);
					}
				}
			}
		}
	}
	return FLIPAA_OK;
}
