/*
 * filter.c - wider reconstruction: a 3x3 filter over a resolved image.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "flipaa_impl.h"

#include <math.h>
#include <string.h>

flipaa_status flipaa_filter_image(flipaa_filter filter, int width, int height,
                                  const float *in, size_t in_stride,
                                  float *out, size_t out_stride)
{
	float w[3];
	int i, j, ch, dx, dy;
	if (!in || !out)
		return FLIPAA_ERROR_NULL;
	if (width < 1 || height < 1 || width > FLIPAA_MAX_DIM || height > FLIPAA_MAX_DIM)
		return FLIPAA_ERROR_SIZE;
	if (in_stride < (size_t)width * 5 || out_stride < (size_t)width * 5)
		return FLIPAA_ERROR_STRIDE;
	switch (filter) {
	case FLIPAA_FILTER_BOX:
		for (j = 0; j < height; j++)
			memcpy(out + (size_t)j * out_stride, in + (size_t)j * in_stride, (size_t)width * 5 * sizeof(float));
		return FLIPAA_OK;
	case FLIPAA_FILTER_TENT3:
		/* tent 1 - |d| / 1.5 at d = -1, 0, 1: 1/3, 1, 1/3, normalised */
		w[0] = w[2] = 0.2f;
		w[1] = 0.6f;
		break;
	case FLIPAA_FILTER_GAUSS3:
		/* exp(-d^2 / (2 * 0.25)) at d = -1, 0, 1, normalised */
		w[0] = w[2] = (float)(exp(-2.0) / (1.0 + 2.0 * exp(-2.0)));
		w[1] = (float)(1.0 / (1.0 + 2.0 * exp(-2.0)));
		break;
	default:
		return FLIPAA_ERROR_OPTION;
	}
	for (j = 0; j < height; j++)
		for (i = 0; i < width; i++)
			for (ch = 0; ch < 5; ch++) {
				/* fixed order: rows top to bottom, each left to right */
				float acc = 0.0f;
				for (dy = -1; dy <= 1; dy++) {
					int y = fa_imin(fa_imax(j + dy, 0), height - 1);
					float row = 0.0f;
					for (dx = -1; dx <= 1; dx++) {
						int x = fa_imin(fa_imax(i + dx, 0), width - 1);
						row = row + w[dx + 1] * in[(size_t)y * in_stride + (size_t)x * 5 + ch];
					}
					acc = acc + w[dy + 1] * row;
				}
				out[(size_t)j * out_stride + (size_t)i * 5 + ch] = acc;
			}
	return FLIPAA_OK;
}
