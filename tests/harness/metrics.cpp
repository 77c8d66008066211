// metrics.cpp - error measures and image I/O, all through OpenImageIO.
//
// Copyright (C) 2026 the flipaa authors.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include <algorithm>
#include <cmath>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "harness.h"

namespace harness {

namespace {

OIIO::ImageBuf to_buf(const Image &img)
{
	OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::FLOAT);
	OIIO::ImageBuf buf(spec);
	buf.set_pixels(OIIO::ROI(0, img.width, 0, img.height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT,
	               img.rgb.data());
	return buf;
}

// Linear working-space value clamped to [0,1] and, if `display`, encoded
// with 1/kDisplayGamma and quantised to 8 bits (kept as float k/255).
OIIO::ImageBuf encode(const Image &img, bool display)
{
	OIIO::ImageBuf lin = to_buf(img);
	OIIO::ImageBuf clamped = OIIO::ImageBufAlgo::clamp(lin, 0.0f, 1.0f);
	if (!display)
		return clamped;
	OIIO::ImageBuf enc = OIIO::ImageBufAlgo::pow(clamped, float(1.0 / kDisplayGamma));
	// quantise as an 8-bit file would: round(v * 255) / 255
	OIIO::ImageSpec spec8(img.width, img.height, 3, OIIO::TypeDesc::UINT8);
	OIIO::ImageBuf q(spec8);
	OIIO::ImageBufAlgo::copy(q, enc, OIIO::TypeDesc::UINT8);
	OIIO::ImageBuf back;
	OIIO::ImageBufAlgo::copy(back, q, OIIO::TypeDesc::FLOAT);
	return back;
}

} // namespace

Metrics score(const Image &img, const Image &ref, const std::vector<uint8_t> *counts,
              int unrefined_max)
{
	Metrics m;
	OIIO::ImageBuf a = encode(img, true), b = encode(ref, true);
	// Quantised differences are multiples of 1/255; the half-step margin
	// makes "> 2/255" mean ">= 3/255" without float fuzz.
	const float t2 = 2.5f / 255.0f, t8 = 8.5f / 255.0f;
	OIIO::ImageBufAlgo::CompareResults c2 = OIIO::ImageBufAlgo::compare(a, b, t2, t2);
	OIIO::ImageBufAlgo::CompareResults c8 = OIIO::ImageBufAlgo::compare(a, b, t8, t8);
	double npix = double(img.width) * double(img.height);
	m.rmse = c2.rms_error;
	m.psnr = c2.PSNR;
	m.maxerr = c2.maxerror;
	m.share2 = double(c2.nfail) / npix;
	m.share8 = double(c8.nfail) / npix;
	if (counts && counts->size() == size_t(img.width) * size_t(img.height)) {
		// the pixels off by > 8/255 in some channel that kept their primary
		// samples only: what detection missed
		OIIO::ImageBuf d = OIIO::ImageBufAlgo::absdiff(a, b);
		OIIO::ImageBuf dmax = OIIO::ImageBufAlgo::maxchan(d);
		std::vector<float> e(size_t(img.width) * size_t(img.height));
		dmax.get_pixels(OIIO::ROI(0, img.width, 0, img.height, 0, 1, 0, 1), OIIO::TypeDesc::FLOAT,
		                e.data());
		size_t missed = 0;
		for (size_t k = 0; k < e.size(); ++k)
			if (e[k] > t8 && (*counts)[k] <= unrefined_max)
				missed++;
		m.missed8 = double(missed) / npix;
	}
	OIIO::ImageBuf la = encode(img, false), lb = encode(ref, false);
	OIIO::ImageBufAlgo::CompareResults cl = OIIO::ImageBufAlgo::compare(la, lb, 1.0f, 1.0f);
	m.lin_rmse = cl.rms_error;
	m.lin_psnr = cl.PSNR;
	m.lin_maxerr = cl.maxerror;
	return m;
}

bool write_image(const Image &img, const std::string &path, std::string &err)
{
	std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
	std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
	OIIO::ImageBuf out;
	if (ext == ".exr" || ext == ".hdr" || ext == ".pfm") {
		out = to_buf(img); // linear float, unclamped
	} else {
		// display encoding, as POV-Ray writes PNG by default
		OIIO::ImageBuf enc = OIIO::ImageBufAlgo::pow(
			OIIO::ImageBufAlgo::clamp(to_buf(img), 0.0f, 1.0f), float(1.0 / kDisplayGamma));
		OIIO::ImageBufAlgo::copy(out, enc, OIIO::TypeDesc::UINT8);
		out.specmod().attribute("oiio:Gamma", float(kDisplayGamma));
	}
	out.specmod().attribute("Software", "flipaa-render");
	if (!out.write(path)) {
		err = out.geterror();
		return false;
	}
	return true;
}

bool write_counts(const std::vector<uint8_t> &counts, int w, int h, const std::string &path,
                  std::string &err)
{
	// Grey level = samples * 255 / (largest count in the image), so the map
	// is visible; the scale is recorded in the description.
	int maxc = 1;
	for (uint8_t c : counts)
		maxc = std::max(maxc, int(c));
	std::vector<uint8_t> px(counts.size());
	for (size_t k = 0; k < counts.size(); ++k)
		px[k] = uint8_t((int(counts[k]) * 255 + maxc / 2) / maxc);
	OIIO::ImageSpec spec(w, h, 1, OIIO::TypeDesc::UINT8);
	spec.attribute("ImageDescription",
	               "flipaa sample counts: grey = samples * 255 / " + std::to_string(maxc));
	OIIO::ImageBuf buf(spec);
	buf.set_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, 1), OIIO::TypeDesc::UINT8, px.data());
	if (!buf.write(path)) {
		err = buf.geterror();
		return false;
	}
	return true;
}

bool read_image(const std::string &path, Image &img, std::string &err)
{
	OIIO::ImageBuf buf(path);
	if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
		err = buf.geterror();
		return false;
	}
	const OIIO::ImageSpec &s = buf.spec();
	if (s.nchannels < 3) {
		err = path + ": need 3 channels";
		return false;
	}
	img = Image(s.width, s.height);
	return buf.get_pixels(OIIO::ROI(s.x, s.x + s.width, s.y, s.y + s.height, 0, 1, 0, 3),
	                      OIIO::TypeDesc::FLOAT, img.rgb.data());
}

} // namespace harness
