/*
 * trace.c - rays to the caller's callback, four at a time, and the samples
 * they bring back: colour, display encoding and the non-finite flag.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "flipaa_impl.h"

#include <math.h>

void fa_tracer_init(fa_tracer *tr, flipaa_trace_fn fn, void *user, flipaa_stats *stats)
{
	tr->fn = fn;
	tr->user = user;
	tr->stats = stats;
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

static uint16_t encode_channel(float c, float inv_gamma)
{
	float e;
	if (!(c > 0.0f))
		return 0;
	if (c >= 1.0f)
		return (uint16_t)FA_ENC_ONE;
	e = inv_gamma == 1.0f ? c : powf(c, inv_gamma);
	return (uint16_t)(e * (float)FA_ENC_ONE + 0.5f);
}

static uint16_t encode_linear(float c)
{
	if (!(c > 0.0f))
		return 0;
	if (c >= 1.0f)
		return (uint16_t)FA_ENC_ONE;
	return (uint16_t)(c * (float)FA_ENC_ONE + 0.5f);
}

void fa_fill_sample(const flipaa_frame *fr, fa_sample *s, const fa_packet *p, int l)
{
	float r = p->r[l], g = p->g[l], b = p->b[l], f = p->f[l], t = p->t[l];
	s->c[0] = r; s->c[1] = g; s->c[2] = b; s->c[3] = f; s->c[4] = t;
	s->bad = !(isfinite(r) && isfinite(g) && isfinite(b) && isfinite(f) && isfinite(t));
	if (s->bad) {
		s->e[0] = s->e[1] = s->e[2] = s->e[3] = 0;
		return;
	}
	s->e[0] = encode_channel(r, fr->inv_gamma);
	s->e[1] = encode_channel(g, fr->inv_gamma);
	s->e[2] = encode_channel(b, fr->inv_gamma);
	s->e[3] = fr->cfg.use_transmit ? encode_linear(t) : 0;
}

flipaa_status fa_trace_store(const flipaa_frame *fr, fa_store *st, const flipaa_rect *own,
                             const fa_tracer *tr)
{
	int c;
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
			if (c == FA_CLASS_H) {
				ol0 = own->y0 / m - 1; ol1 = own->y1 / m + 1; op0 = own->x0; op1 = own->x1 - 1;
			} else if (c == FA_CLASS_V) {
				ol0 = own->x0 / m - 1; ol1 = own->x1 / m + 1; op0 = own->y0; op1 = own->y1 - 1;
			} else {
				ol0 = own->y0 / 2 - 1; ol1 = own->y1 / 2 + 1; op0 = own->x0 / 2 - 1; op1 = own->x1 / 2 + 1;
			}
			l0 = fa_imax(l0, ol0); l1 = fa_imin(l1, ol1);
			p0 = fa_imax(p0, op0); p1 = fa_imin(p1, op1);
			if (l0 > l1 || p0 > p1)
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
				size_t idx[4];
				int l, any = 0;
				for (l = 0; l < 4; l++) {
					fa_ref r;
					r.cls = c;
					r.line = 2 * lg + (l >> 1);
					r.pos = 2 * pg + (l & 1);
					p.valid[l] = 0;
					p.x[l] = p.y[l] = 0.0;
					if (r.line < cr->line0 || r.line >= cr->line0 + cr->nlines ||
					    r.pos < cr->pos0 || r.pos >= cr->pos0 + cr->npos)
						continue;
					if (own) {
						int ox, oy;
						fa_sample_owner(fr->cfg.primary, &fr->win, &r, &ox, &oy);
						if (ox < own->x0 || ox >= own->x1 || oy < own->y0 || oy >= own->y1)
							continue;
					}
					p.valid[l] = -1;
					idx[l] = fa_store_index(st, &r);
					fa_sample_position(fr->cfg.primary, &r, &p.x[l], &p.y[l]);
					any = 1;
				}
				if (!any)
					continue;
				if (fa_trace_packet(tr, &p, FLIPAA_RAYS_PRIMARY))
					return FLIPAA_ERROR_ABORTED;
				for (l = 0; l < 4; l++) {
					if (!p.valid[l])
						continue;
					fa_fill_sample(fr, &st->s[idx[l]], &p, l);
					if (st->s[idx[l]].bad)
						tr->stats->nonfinite_samples++;
				}
			}
		}
	}
	return FLIPAA_OK;
}
