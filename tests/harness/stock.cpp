// stock.cpp - POV-Ray's own anti-aliasing (+AM1, +AM2) played on a source.
//
// Copyright (C) 2026 the flipaa authors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// So that playback can read an +AM4 setting against stock's whole curve
// (the stock-equivalent speed-up of corpus-report) without POV-Ray, this
// file renders the seven stock settings of the corpus by the rules of
// POV-Ray 3.7's tracetask.cpp (read there and written anew, not copied):
//
//   +AM1 +A<T> +R<R>  every pixel's centre is traced, in raster order; a
//       pixel whose colour differs from its left or upper neighbour's (as
//       they stand then) by at least T is supersampled, and so is that
//       neighbour if it was not yet: R x R samples at the centres of an
//       R x R grid, averaged with the centre sample (R*R + 1 weights).
//   +AM2 +A<T> +R<R>  every pixel corner is traced (shared by 4 pixels); a
//       square whose 4 corners hold a pair differing by at least T is split
//       into 4, tracing its edge midpoints and centre (shared inside the
//       pixel only), down to R - 1 splits; a square's colour is the mean of
//       its 4 corners, a split one's the mean of its 4 quarters.
//
// Colours are compared as POV-Ray does: the sum over R, G, B of the
// absolute differences of the colours raised to 1/gamma (its antialias
// gamma, 2.5 unless +AG says otherwise; here the kernel's --gamma).
//
// What differs from POV-Ray, and why it is small: no jitter (stock's +J
// moves +AM1's points by up to 1/(2R) px and +AM2's by 1/(2^R + 1) px
// around their lattice points); one block for the whole frame (POV-Ray
// traces a one-pixel frame around each of its blocks, 0.05-0.12 rays/px
// more on the corpus at 320x240, and does not supersample across block
// borders); no neighbour
// outside the image (POV-Ray traces a row above and a column left of the
// image and compares with them).  So these rows cost stock slightly fewer
// rays than POV-Ray's own statistics say.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "harness.h"

namespace harness {

namespace {

struct Colour {
	double c[3];
};

Colour sample_at(const Source &src, double x, double y)
{
	float f[3];
	src.sample(x, y, f);
	return Colour{{f[0], f[1], f[2]}};
}

// POV-Ray's colour distance on gamma-encoded values
double distance(const Colour &a, const Colour &b, double inv_gamma)
{
	double d = 0.0;
	for (int k = 0; k < 3; ++k) {
		double ea = a.c[k] > 0.0 ? std::pow(a.c[k], inv_gamma) : 0.0;
		double eb = b.c[k] > 0.0 ? std::pow(b.c[k], inv_gamma) : 0.0;
		d += std::fabs(ea - eb);
	}
	return d;
}

// One pixel of +AM2: a (n+1) x (n+1) lattice of its points, n = 2^(R-1).
struct Am2Pixel {
	const Source *src;
	double x0, y0; // the pixel's upper-left corner in trace coordinates
	int n;
	double thr, inv_gamma;
	std::vector<Colour> c;
	std::vector<char> have;
	uint64_t rays = 0;

	Colour &at(int a, int b) { return c[size_t(b) * size_t(n + 1) + size_t(a)]; }
	void trace(int a, int b)
	{
		size_t k = size_t(b) * size_t(n + 1) + size_t(a);
		if (have[k])
			return;
		c[k] = sample_at(*src, x0 + double(a) / n, y0 + double(b) / n);
		have[k] = 1;
		++rays;
	}
	// the square of lattice side `s` at lattice point (a, b)
	Colour square(int a, int b, int s, int level)
	{
		const Colour *q[4] = {&at(a, b), &at(a + s, b), &at(a, b + s), &at(a + s, b + s)};
		bool split = false;
		for (int u = 0; u < 4 && level > 0 && !split; ++u)
			for (int v = u + 1; v < 4 && !split; ++v)
				split = distance(*q[u], *q[v], inv_gamma) >= thr;
		Colour out{{0, 0, 0}};
		if (!split) {
			for (int k = 0; k < 3; ++k)
				out.c[k] = (q[0]->c[k] + q[1]->c[k] + q[2]->c[k] + q[3]->c[k]) / 4.0;
			return out;
		}
		const int h = s / 2;
		trace(a, b + h);
		trace(a + h, b);
		trace(a + s, b + h);
		trace(a + h, b + s);
		trace(a + h, b + h);
		Colour r[4] = {square(a, b, h, level - 1), square(a + h, b, h, level - 1),
		               square(a, b + h, h, level - 1), square(a + h, b + h, h, level - 1)};
		for (int k = 0; k < 3; ++k)
			out.c[k] = (r[0].c[k] + r[1].c[k] + r[2].c[k] + r[3].c[k]) / 4.0;
		return out;
	}
};

void put(RenderResult &r, int i, int j, const Colour &c, uint64_t samples)
{
	float *o = r.image.at(i, j);
	for (int k = 0; k < 3; ++k)
		o[k] = float(c.c[k]);
	r.counts[size_t(j) * size_t(r.image.width) + size_t(i)] =
	    uint8_t(samples > 255 ? 255 : samples);
}

void render_am2(const Source &src, const StockSetting &s, double inv_gamma, RenderResult &r)
{
	const int W = src.width, H = src.height, n = 1 << (s.depth - 1);
	std::vector<Colour> corner(size_t(W + 1) * size_t(H + 1));
	for (int j = 0; j <= H; ++j)
		for (int i = 0; i <= W; ++i)
			corner[size_t(j) * size_t(W + 1) + size_t(i)] = sample_at(src, i - 0.5, j - 0.5);
	r.rays = uint64_t(W + 1) * uint64_t(H + 1);
	Am2Pixel px;
	px.src = &src;
	px.n = n;
	px.thr = s.threshold;
	px.inv_gamma = inv_gamma;
	px.c.resize(size_t(n + 1) * size_t(n + 1));
	for (int j = 0; j < H; ++j)
		for (int i = 0; i < W; ++i) {
			px.x0 = i - 0.5;
			px.y0 = j - 0.5;
			px.have.assign(px.c.size(), 0);
			px.rays = 0;
			const int cs[4][2] = {{0, 0}, {n, 0}, {0, n}, {n, n}};
			for (auto &q : cs) {
				px.at(q[0], q[1]) = corner[size_t(j + q[1] / n) * size_t(W + 1) + size_t(i + q[0] / n)];
				px.have[size_t(q[1]) * size_t(n + 1) + size_t(q[0])] = 1;
			}
			Colour c = px.square(0, 0, n, s.depth - 1);
			r.rays += px.rays;
			put(r, i, j, c, 4 + px.rays);
		}
}

void render_am1(const Source &src, const StockSetting &s, double inv_gamma, RenderResult &r)
{
	const int W = src.width, H = src.height, R = s.depth;
	std::vector<Colour> pix(size_t(W) * size_t(H));
	std::vector<char> done(pix.size(), 0);
	auto supersample = [&](int i, int j) {
		Colour &c = pix[size_t(j) * size_t(W) + size_t(i)];
		for (int b = 0; b < R; ++b)
			for (int a = 0; a < R; ++a) {
				Colour t = sample_at(src, i - 0.5 + (a + 0.5) / R, j - 0.5 + (b + 0.5) / R);
				for (int k = 0; k < 3; ++k)
					c.c[k] += t.c[k];
			}
		for (int k = 0; k < 3; ++k)
			c.c[k] /= double(R * R + 1);
		done[size_t(j) * size_t(W) + size_t(i)] = 1;
		r.rays += uint64_t(R) * uint64_t(R);
	};
	r.rays = 0;
	for (int j = 0; j < H; ++j)
		for (int i = 0; i < W; ++i) {
			const size_t k = size_t(j) * size_t(W) + size_t(i);
			pix[k] = sample_at(src, i, j);
			r.rays++;
			bool left = i > 0 && distance(pix[k - 1], pix[k], inv_gamma) >= s.threshold;
			bool top = j > 0 && distance(pix[k - size_t(W)], pix[k], inv_gamma) >= s.threshold;
			if (left && !done[k - 1])
				supersample(i - 1, j);
			if (top && !done[k - size_t(W)])
				supersample(i, j - 1);
			if (left || top)
				supersample(i, j);
		}
	for (int j = 0; j < H; ++j)
		for (int i = 0; i < W; ++i) {
			const size_t k = size_t(j) * size_t(W) + size_t(i);
			put(r, i, j, pix[k], done[k] ? uint64_t(R) * uint64_t(R) + 1 : 1);
		}
}

bool parse_double(const std::string &s, double &v)
{
	char *end = nullptr;
	v = std::strtod(s.c_str(), &end);
	return !s.empty() && end && *end == '\0';
}

} // namespace

const std::vector<std::string> &stock_names()
{
	static const std::vector<std::string> names = {
	    "am1-default", "am1-a0.1", "am1-uniform-r3", "am2-default",
	    "am2-a0.1",    "am2-uniform-r2", "am2-uniform-r3"};
	return names;
}

bool parse_stock(const std::string &name, StockSetting &s, std::string &err)
{
	err.clear();
	if (name.size() < 5 || name.compare(0, 2, "am") != 0 || (name[2] != '1' && name[2] != '2') ||
	    name[3] != '-')
		return false; // not a stock name at all
	s.method = name[2] - '0';
	s.threshold = 0.3;
	s.depth = 3;
	std::string rest = name.substr(4);
	size_t r = rest.rfind("-r");
	if (r != std::string::npos) {
		std::string d = rest.substr(r + 2);
		char *end = nullptr;
		long v = std::strtol(d.c_str(), &end, 10);
		if (d.empty() || *end != '\0' || v < 1 || v > 9) {
			err = name + ": the depth after -r must be 1..9 (POV-Ray's +R range)";
			return true;
		}
		s.depth = int(v);
		rest = rest.substr(0, r);
	}
	if (rest == "default") {
		// +A0.3, POV-Ray's default threshold
	} else if (rest == "uniform") {
		s.threshold = 0.0;
	} else if (rest.size() > 1 && rest[0] == 'a') {
		double t;
		if (!parse_double(rest.substr(1), t) || !(t >= 0.0 && t <= 1.0)) {
			err = name + ": the threshold after a must be 0..1 (POV-Ray's +A range)";
			return true;
		}
		s.threshold = t;
	} else {
		err = name + ": expected am1-|am2- then default, a<threshold> or uniform, "
		             "optionally -r<depth>";
		return true;
	}
	return true;
}

RenderResult render_stock(const Source &src, const StockSetting &s, double gamma)
{
	RenderResult r;
	if (!(gamma > 0.0)) {
		r.error = "stock rows need a gamma > 0";
		return r;
	}
	r.image = Image(src.width, src.height);
	r.counts.assign(size_t(src.width) * size_t(src.height), 0);
	r.pixels = uint64_t(src.width) * uint64_t(src.height);
	auto t0 = std::chrono::steady_clock::now();
	if (s.method == 1)
		render_am1(src, s, 1.0 / gamma, r);
	else
		render_am2(src, s, 1.0 / gamma, r);
	r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
	return r;
}

} // namespace harness
