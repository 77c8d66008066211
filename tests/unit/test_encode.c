/*
 * test_encode.c - the display encoding's table gives powf's bits.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * fa_encode counts the thresholds at or below a colour; that equals
 * fa_encode_powf (the specification) for every float only if the encoding
 * is monotone and every threshold is exact.  Checked for several gammas on
 * every float within 64 of each threshold (where a wrong threshold or a
 * non-monotone step would show) and on every 61st float of (0, 1), plus
 * the special values; FLIPAA_TEST_EXHAUSTIVE=1 checks every float of (0, 1)
 * for gammas 2.2 and 2.5 (about a minute).
 */
#include "testutil.h"
#include "flipaa_impl.h"

static uint64_t mismatches;

static void check_float(const fa_encoder *en, float c)
{
	uint16_t got = fa_encode(en, c), want = fa_encode_powf(c, en->inv_gamma);
	if (got != want && mismatches++ < 5)
		fprintf(stderr, "gamma 1/%g: encoding of %a is %u by table, %u by powf\n", (double)en->inv_gamma,
		        (double)c, got, want);
}

static void check_gamma(double gamma, int exhaustive)
{
	flipaa_config cfg;
	fa_encoder en;
	uint32_t u, k;
	static const float specials[] = { 0.0f, -0.0f, 1.0f, 2.0f, -1.0f, 1e-45f, 1e-40f, 0.99999994f, INFINITY, -INFINITY };
	uint64_t before = mismatches;
	size_t i;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST);
	cfg.gamma = gamma;
	CHECK_STATUS(fa_encoder_init(&cfg, &en), FLIPAA_OK);
	if (!en.linear) {
		for (k = 1; k <= FA_ENC_ONE; k++) {
			uint32_t t = fa_bits_of(en.up[k]), lo = t > 65 ? t - 64 : 1, hi = t + 64 < 0x3f800000u ? t + 64 : 0x3f7fffffu;
			CHECK(en.up[k] >= en.up[k - 1]);
			for (u = lo; u <= hi; u++)
				check_float(&en, fa_float_of(u));
		}
	}
	for (u = 1; u < 0x3f800000u; u += exhaustive ? 1 : 61)
		check_float(&en, fa_float_of(u));
	for (i = 0; i < sizeof specials / sizeof specials[0]; i++)
		check_float(&en, specials[i]);
	check_float(&en, NAN);
	CHECK(mismatches == before);
	printf("gamma %g: %s\n", gamma, mismatches == before ? "table = powf" : "MISMATCH");
	fa_encoder_free(&cfg, &en);
}

int main(void)
{
	static const double gammas[] = { 2.2, 2.5, 1.0, 1.8, 0.45, 0.1, 10.0 };
	const char *ex = getenv("FLIPAA_TEST_EXHAUSTIVE");
	size_t i;
	for (i = 0; i < sizeof gammas / sizeof gammas[0]; i++)
		check_gamma(gammas[i], ex && !strcmp(ex, "1") && i < 2);
	return tu_failures ? 1 : 0;
}
