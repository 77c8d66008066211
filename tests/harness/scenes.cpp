// scenes.cpp - analytic test scenes and their brute-force references.
//
// Copyright (C) 2026 the flipaa authors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Every scene is a shading function of the continuous image position
// (px, py) = (x + 0.5, y + 0.5), in [0, W] x [0, H], returning a linear
// working-space colour.  Each one stresses one aliasing mechanism:
//
//   zoneplate   cos(pi r^2 / R), 1 cycle/pixel at the corners (moire)
//   siemens     48-spoke star, hard edges converging to the centre
//   lines       16 thin lines (0.15..0.5 px) at 16 angles
//   checker     perspective checkerboard to the horizon, sky above
//   shadow      hard-shadow ellipse and a thin bar on a shaded ground
//   highlights  tiny HDR discs (~1e3, radius 0.05..0.5 px) on dark ground
//   ramp        slow colour ramp (nothing to refine)
//   flat        constant grey (nothing to refine)
//
// Change kSceneVersion (harness.h) when a definition changes: it is part of
// the reference cache key.
#include <cmath>
#include <cstdio>
#include <thread>
#include <unistd.h>

#include <OpenImageIO/imagebuf.h>

#include "harness.h"

namespace harness {

namespace {

const double kPi = 3.14159265358979323846;

uint32_t mix32(uint32_t h)
{
	h ^= h >> 16;
	h *= 0x7feb352du;
	h ^= h >> 15;
	h *= 0x846ca68bu;
	h ^= h >> 16;
	return h;
}

class Analytic : public Source {
public:
	Analytic(std::string n, int w, int h) : nm(std::move(n))
	{
		width = w;
		height = h;
	}
	std::string name() const override { return nm; }
	void sample(double x, double y, float rgb[3]) const override
	{
		double c[3];
		shade(x + 0.5, y + 0.5, c);
		rgb[0] = float(c[0]);
		rgb[1] = float(c[1]);
		rgb[2] = float(c[2]);
	}
	virtual void shade(double px, double py, double c[3]) const = 0;

private:
	std::string nm;
};

inline void grey(double c[3], double v) { c[0] = c[1] = c[2] = v; }

class ZonePlate : public Analytic {
public:
	using Analytic::Analytic;
	void shade(double px, double py, double c[3]) const override
	{
		double cx = 0.5 * width, cy = 0.5 * height;
		double R = std::sqrt(cx * cx + cy * cy);
		double dx = px - cx, dy = py - cy;
		grey(c, 0.5 + 0.5 * std::cos(kPi * (dx * dx + dy * dy) / R));
	}
};

class Siemens : public Analytic {
public:
	using Analytic::Analytic;
	void shade(double px, double py, double c[3]) const override
	{
		double a = std::atan2(py - 0.5 * height, px - 0.5 * width);
		grey(c, std::sin(24.0 * a) >= 0.0 ? 0.9 : 0.05);
	}
};

class Lines : public Analytic {
public:
	Lines(std::string n, int w, int h) : Analytic(std::move(n), w, h)
	{
		for (int k = 0; k < 16; ++k) {
			double th = (k * 11.25 + 2.0) * kPi / 180.0;
			L[k].nx = -std::sin(th);
			L[k].ny = std::cos(th);
			L[k].ox = w * (k + 0.5) / 16.0;
			L[k].oy = h * (0.3 + 0.4 * ((k * 7) % 16) / 15.0);
			L[k].half = 0.5 * (0.15 + 0.05 * (k % 8));
		}
	}
	void shade(double px, double py, double c[3]) const override
	{
		for (int k = 0; k < 16; ++k) {
			double d = (px - L[k].ox) * L[k].nx + (py - L[k].oy) * L[k].ny;
			if (std::fabs(d) < L[k].half) {
				grey(c, 1.0);
				return;
			}
		}
		grey(c, 0.05);
	}

private:
	struct Line { double nx, ny, ox, oy, half; } L[16];
};

class Checker : public Analytic {
public:
	using Analytic::Analytic;
	void shade(double px, double py, double c[3]) const override
	{
		double yh = 0.3 * height;
		if (py <= yh) {
			double t = 0.5 + 0.5 * (yh - py) / yh;
			c[0] = 0.3 * t;
			c[1] = 0.5 * t;
			c[2] = 0.9 * t;
			return;
		}
		double f = 0.5 * width, camh = 1.0;
		double z = f * camh / (py - yh);
		double X = (px - 0.5 * width) * z / f;
		long p = long(std::floor(X)) + long(std::floor(z));
		if (p & 1) {
			c[0] = 0.9; c[1] = 0.85; c[2] = 0.8;
		} else {
			c[0] = 0.05; c[1] = 0.08; c[2] = 0.1;
		}
	}
};

class Shadow : public Analytic {
public:
	using Analytic::Analytic;
	void shade(double px, double py, double c[3]) const override
	{
		double lit = 0.6 + 0.4 * px / width;
		c[0] = 0.8 * lit;
		c[1] = 0.7 * lit;
		c[2] = 0.5 * lit;
		// rotated ellipse
		double ex = px - 0.45 * width, ey = py - 0.55 * height;
		double ca = std::cos(0.35), sa = std::sin(0.35);
		double u = (ca * ex + sa * ey) / (0.3 * width);
		double v = (-sa * ex + ca * ey) / (0.22 * height);
		bool in = u * u + v * v < 1.0;
		// thin slanted bar, 0.7 px wide, from the ellipse to the top right
		double nx = -std::sin(0.6), ny = std::cos(0.6);
		double d = (px - 0.75 * width) * nx + (py - 0.3 * height) * ny;
		if (std::fabs(d) < 0.35 && py < 0.55 * height)
			in = true;
		if (in) {
			c[0] = 0.1 * lit;
			c[1] = 0.1 * lit;
			c[2] = 0.2 * lit;
		}
	}
};

// One candidate highlight per 12x12 px cell; the disc stays at least 1 px
// inside its cell, so a position needs to look at its own cell only.
class Highlights : public Analytic {
public:
	using Analytic::Analytic;
	void shade(double px, double py, double c[3]) const override
	{
		const double cell = 12.0;
		long ci = long(std::floor(px / cell)), cj = long(std::floor(py / cell));
		uint32_t h = hash4(uint32_t(ci), uint32_t(cj), 77u, 5u);
		c[0] = 0.02; c[1] = 0.02; c[2] = 0.025;
		if ((h & 3u) == 0u) // three cells in four are empty
			return;
		double hx = ci * cell + 1.0 + (cell - 2.0) * hash_unit(uint32_t(ci), uint32_t(cj), 77u, 1u);
		double hy = cj * cell + 1.0 + (cell - 2.0) * hash_unit(uint32_t(ci), uint32_t(cj), 77u, 2u);
		double r = 0.05 + 0.45 * hash_unit(uint32_t(ci), uint32_t(cj), 77u, 3u);
		double dx = px - hx, dy = py - hy;
		if (dx * dx + dy * dy < r * r) {
			c[0] = 1000.0; c[1] = 900.0; c[2] = 800.0;
		}
	}
};

class Ramp : public Analytic {
public:
	using Analytic::Analytic;
	void shade(double px, double py, double c[3]) const override
	{
		c[0] = 0.1 + 0.8 * px / width;
		c[1] = 0.1 + 0.8 * py / height;
		c[2] = 0.5;
	}
};

class Flat : public Analytic {
public:
	using Analytic::Analytic;
	void shade(double, double, double c[3]) const override { grey(c, 0.5); }
};

} // namespace

uint32_t hash4(uint32_t a, uint32_t b, uint32_t c, uint32_t d)
{
	return mix32(a + mix32(b + mix32(c + mix32(d + 0x2545f491u))));
}

const std::vector<std::string> &scene_names()
{
	static const std::vector<std::string> names = {
		"zoneplate", "siemens", "lines", "checker",
		"shadow", "highlights", "ramp", "flat"};
	return names;
}

std::unique_ptr<Source> make_scene(const std::string &n, int w, int h)
{
	if (n == "zoneplate") return std::unique_ptr<Source>(new ZonePlate(n, w, h));
	if (n == "siemens") return std::unique_ptr<Source>(new Siemens(n, w, h));
	if (n == "lines") return std::unique_ptr<Source>(new Lines(n, w, h));
	if (n == "checker") return std::unique_ptr<Source>(new Checker(n, w, h));
	if (n == "shadow") return std::unique_ptr<Source>(new Shadow(n, w, h));
	if (n == "highlights") return std::unique_ptr<Source>(new Highlights(n, w, h));
	if (n == "ramp") return std::unique_ptr<Source>(new Ramp(n, w, h));
	if (n == "flat") return std::unique_ptr<Source>(new Flat(n, w, h));
	return nullptr;
}

Image scene_reference(const Source &scene, const std::string &scene_name,
                      const std::string &cache_dir, int threads, bool verbose)
{
	const int W = scene.width, H = scene.height, G = kReferenceGrid;
	std::string path;
	if (!cache_dir.empty()) {
		char key[256];
		std::snprintf(key, sizeof key, "/ref-v%d-%s-%dx%d-g%d.exr", kSceneVersion,
		              scene_name.c_str(), W, H, G);
		path = cache_dir + key;
		Image cached;
		std::string err;
		if (access(path.c_str(), R_OK) == 0 && read_image(path, cached, err) &&
		    cached.width == W && cached.height == H) {
			if (verbose)
				std::fprintf(stderr, "reference: %s (cached)\n", path.c_str());
			return cached;
		}
	}
	Image ref(W, H);
	parallel_for(H, threads, [&](int j) {
		for (int i = 0; i < W; ++i) {
			double acc[3] = {0, 0, 0};
			for (int b = 0; b < G; ++b)
				for (int a = 0; a < G; ++a) {
					uint32_t s = uint32_t(a + G * b);
					double x = i - 0.5 + (a + hash_unit(uint32_t(i), uint32_t(j), s, 0x51u)) / G;
					double y = j - 0.5 + (b + hash_unit(uint32_t(i), uint32_t(j), s, 0x52u)) / G;
					float c[3];
					scene.sample(x, y, c);
					acc[0] += c[0];
					acc[1] += c[1];
					acc[2] += c[2];
				}
			float *o = ref.at(i, j);
			for (int k = 0; k < 3; ++k)
				o[k] = float(acc[k] / double(G * G));
		}
	});
	if (!path.empty()) {
		// write to a private name, then rename: parallel tests may race
		std::string tmp = path.substr(0, path.size() - 4) + ".tmp" +
		                  std::to_string(long(getpid())) + ".exr";
		std::string err;
		if (write_image(ref, tmp, err) && std::rename(tmp.c_str(), path.c_str()) == 0) {
			if (verbose)
				std::fprintf(stderr, "reference: %s (computed)\n", path.c_str());
		} else {
			std::fprintf(stderr, "warning: cannot cache reference %s: %s\n", path.c_str(),
			             err.c_str());
			std::remove(tmp.c_str());
		}
	}
	return ref;
}

} // namespace harness
