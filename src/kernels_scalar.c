/*
 * kernels_scalar.c - the scalar reference of every per-ISA kernel.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * This file is the specification: the SSE twins must give the same bits,
 * which they can because gradients are exact integer arithmetic and the
 * resolve adds floats in exactly the order written here (the library is
 * built with -ffp-contract=off, so no FMA contraction changes it).
 */
#include "flipaa_impl.h"

static uint32_t absdiff(uint16_t a, uint16_t b)
{
	return a > b ? (uint32_t)(a - b) : (uint32_t)(b - a);
}

void fa_gradients_scalar(const fa_grad_job *job)
{
	const int n = job->n, k = job->k, st = job->stride;
	const uint16_t *e = job->e;
	int p, a, b;
	for (p = 0; p < n; p++) {
		uint32_t gmax = 0, gsum = 0;
		for (a = 0; a < k; a++) {
			for (b = a + 1; b < k; b++) {
				const uint16_t *ea = e + (size_t)(a * 4) * st + p;
				const uint16_t *eb = e + (size_t)(b * 4) * st + p;
				uint32_t d0 = absdiff(ea[0], eb[0]);
				uint32_t d1 = absdiff(ea[st], eb[st]);
				uint32_t d2 = absdiff(ea[2 * st], eb[2 * st]);
				uint32_t d3 = absdiff(ea[3 * st], eb[3 * st]);
				uint32_t g;
				if (job->metric == FLIPAA_METRIC_SUM) {
					g = d0 + d1 + d2 + d3;
				} else if (job->metric == FLIPAA_METRIC_MAX) {
					g = d0 > d1 ? d0 : d1;
					g = g > d2 ? g : d2;
					g = g > d3 ? g : d3;
				} else {
					int32_t l = FA_LUMA_R * ((int32_t)ea[0] - eb[0]) +
					            FA_LUMA_G * ((int32_t)ea[st] - eb[st]) +
					            FA_LUMA_B * ((int32_t)ea[2 * st] - eb[2 * st]);
					g = (uint32_t)(l < 0 ? -l : l) + FA_LUMA_ONE * d3;
				}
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
	const int n = job->n, k = job->k, st = job->stride;
	int p, ch, s;
	for (p = 0; p < n; p++) {
		float *o = job->out + (size_t)p * job->out_pixel_stride;
		float cnt = job->count[p], pw = job->pw[p];
		for (ch = 0; ch < 5; ch++) {
			float sum = job->c[(size_t)ch * st + p];
			for (s = 1; s < k; s++)
				sum = sum + job->c[(size_t)(s * 5 + ch) * st + p];
			sum = pw * sum;
			sum = sum + job->rsum[(size_t)ch * st + p];
			o[ch] = cnt > 0.0f ? sum / cnt : 0.0f;
		}
	}
}
