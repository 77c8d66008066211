// field.cpp - dense-field playback source and its shifted box reference.
//
// Copyright (C) 2026 the flipaa authors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// A dense field is a no-AA render at S times the target resolution.  Target
// pixel (i, j) covers dense pixels [S*i, S*i+S) x [S*j, S*j+S).  A trace
// position (x, y) (pixel centre at integer coordinates) is read at dense
// index (S*(x+0.5), S*(y+0.5)): a pattern point (u, v) of pixel i lands on
// S*i + S*u, so u = 1 of pixel i and u = 0 of pixel i+1 read the same dense
// sample and every pattern is shifted by the same +1/(2S) pixel.  Positions
// that are not multiples of 1/S are rounded to the nearest dense index (ties
// to even, so half-lattice points do not all move the same way) and counted.  Indices are clamped to the field.
#include <cmath>

#include <OpenImageIO/imagebuf.h>

#include "harness.h"

namespace harness {

std::unique_ptr<FieldSource> FieldSource::load(const std::string &path, int scale,
                                               std::string &err)
{
	if (scale < 1) {
		err = "scale must be >= 1";
		return nullptr;
	}
	OIIO::ImageBuf buf(path);
	if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
		err = "cannot read " + path + ": " + buf.geterror();
		return nullptr;
	}
	const OIIO::ImageSpec &spec = buf.spec();
	if (spec.nchannels < 3) {
		err = path + ": need at least 3 channels";
		return nullptr;
	}
	if (spec.width % scale || spec.height % scale) {
		err = path + ": size " + std::to_string(spec.width) + "x" +
		      std::to_string(spec.height) + " is not a multiple of the scale " +
		      std::to_string(scale);
		return nullptr;
	}
	std::unique_ptr<FieldSource> f(new FieldSource);
	f->scale = scale;
	f->dense_w = spec.width;
	f->dense_h = spec.height;
	f->width = spec.width / scale;
	f->height = spec.height / scale;
	f->dense.resize(size_t(spec.width) * size_t(spec.height) * 3);
	OIIO::ROI roi(spec.x, spec.x + spec.width, spec.y, spec.y + spec.height, 0, 1, 0, 3);
	if (!buf.get_pixels(roi, OIIO::TypeDesc::FLOAT, f->dense.data())) {
		err = path + ": get_pixels failed: " + buf.geterror();
		return nullptr;
	}
	std::string base = path;
	size_t slash = base.find_last_of('/');
	if (slash != std::string::npos)
		base = base.substr(slash + 1);
	size_t dot = base.find_last_of('.');
	if (dot != std::string::npos)
		base = base.substr(0, dot);
	f->label = base;
	return f;
}

int FieldSource::index(double pos, int limit) const
{
	double d = double(scale) * (pos + 0.5);
	double r = std::nearbyint(d); // ties to even: no systematic shift
	long k = long(r);
	if (k < 0)
		k = 0;
	if (k > limit - 1)
		k = limit - 1;
	return int(k);
}

void FieldSource::sample(double x, double y, float rgb[3]) const
{
	double dx = double(scale) * (x + 0.5), dy = double(scale) * (y + 0.5);
	if (std::fabs(dx - std::nearbyint(dx)) > 1e-9 || std::fabs(dy - std::nearbyint(dy)) > 1e-9)
		nrounded.fetch_add(1, std::memory_order_relaxed);
	int ix = index(x, dense_w), iy = index(y, dense_h);
	const float *p = &dense[(size_t(iy) * size_t(dense_w) + size_t(ix)) * 3];
	rgb[0] = p[0];
	rgb[1] = p[1];
	rgb[2] = p[2];
}

Image FieldSource::reference() const
{
	Image ref(width, height);
	const int S = scale;
	const double norm = 1.0 / (double(S) * double(S));
	for (int j = 0; j < height; ++j)
		for (int i = 0; i < width; ++i) {
			double acc[3] = {0, 0, 0};
			for (int b = 0; b <= S; ++b) {
				double wy = (b == 0 || b == S) ? 0.5 : 1.0;
				int dy = S * j + b;
				if (dy > dense_h - 1)
					dy = dense_h - 1;
				for (int a = 0; a <= S; ++a) {
					double w = wy * ((a == 0 || a == S) ? 0.5 : 1.0);
					int dx = S * i + a;
					if (dx > dense_w - 1)
						dx = dense_w - 1;
					const float *p = &dense[(size_t(dy) * size_t(dense_w) + size_t(dx)) * 3];
					acc[0] += w * p[0];
					acc[1] += w * p[1];
					acc[2] += w * p[2];
				}
			}
			float *o = ref.at(i, j);
			o[0] = float(acc[0] * norm);
			o[1] = float(acc[1] * norm);
			o[2] = float(acc[2] * norm);
		}
	return ref;
}

} // namespace harness
