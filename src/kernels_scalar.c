/*
 * kernels_scalar.c - the scalar reference of the two stages that have SSE
 * twins: the pair-wise gradients of a row of pixels (detection) and the
 * resolve of a row (the box filter's division).
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * The SSE twins must give the same bits as these loops, which they can
 * because gradients are exact integer arithmetic (fa_gradient in
 * flipaa_impl.h defines one gradient) and the resolve adds floats in
 * exactly the order written here (the library is built with
 * -ffp-contract=off, so no FMA contraction changes it).  Every other stage
 * (tracing, decisions, refinement, weights) has one implementation only,
 * in detect.c, refine.c and tile.c, which is its own specification.
 */
#include "flipaa_impl.h"

void fa_gradients_scalar(const fa_grad_job *job)
{
	const int n = job->n, k = job->k, st = job->stride;
	int p, a, b, ch;
	for (p = 0; p < n; p++) {
		uint16_t e[4][4];
		uint32_t gmax = 0, gsum = 0;
		for (a = 0; a < k; a++) {
			for (ch = 0; ch < 3; ch++)
				e[a][ch] = job->e[(size_t)(a * 4 + ch) * st + p];
			e[a][3] = job->nch == 4 ? job->e[(size_t)(a * 4 + 3) * st + p] : 0;
		}
		for (a = 0; a < k; a++) {
			for (b = a + 1; b < k; b++) {
				uint32_t g = fa_gradient(e[a], e[b]);
				gsum += g;
				if (g > gmax)
					gmax = g;
			}
		}
		job->gmax[p] = gmax;
		job->gsum[p] = gsum;
	}
}

void fa_resolve_scalar(const fa_resolve_job *job)
{
	const int n = job->n, k = job->k, rec = job->rec;
	int p, ch, s;
	for (p = 0; p < n; p++) {
		float *o = job->out + (size_t)p * 5, v[FA_CH];
		const float cnt = job->count[p], pw = job->pw[p];
		const float *c[4] = { NULL, NULL, NULL, NULL };
		for (s = 0; s < k; s++)
			c[s] = job->c + (size_t)rec * (job->idx ? job->idx[(size_t)s * n + p] : (size_t)s * n + p);
		for (ch = 0; ch < FA_CH; ch++) {
			float sum = ch < rec ? c[0][ch] : 0.0f;
			for (s = 1; s < k; s++)
				sum = sum + (ch < rec ? c[s][ch] : 0.0f);
			sum = pw * sum;
			sum = sum + job->rsum[(size_t)p * FA_CH + ch];
			v[ch] = cnt > 0.0f ? sum / cnt : 0.0f;
		}
		o[0] = v[0];
		o[1] = v[1];
		o[2] = v[2];
		o[3] = 0.0f;
		o[4] = v[FA_CH_TRANSMIT];
	}
}
